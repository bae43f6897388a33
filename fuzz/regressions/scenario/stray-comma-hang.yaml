# er with one knob turned.
name:r with one knob turned.# One-knob ladder 'smooss'
# Long variant: 20 s at 20 fror:
 adder 'smooss', leve sigma_rad: 0.01
,   leve.004, offsetrs: {trun