name: "a\nfps: 60"
