// The fit page in headless Chromium, as a user would use it: load it, drag the pelvis, move a knee
// slider, see the overlay change, save, and find the saved pose in OUT/init.csv; refine the pose
// against the frame's silhouette, see it agree better, and save the refined pose with how far it
// moved in OUT/fit.json; bad requests get HTTP 400 with a message. Usage: node fit_page_test.mjs SKISKILL_EXE SCRATCH_DIR
// (CTest runs it: tests/CMakeLists.txt). Exit 0 when every check holds, 1 otherwise.
import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

let chromium;
try {
  ({ chromium } = await import("playwright-core"));
} catch (e) {
  console.error("playwright-core is missing: npm ci --prefix tests/browser (tools/install_deps.sh does it)");
  process.exit(1);
}

const [exe, scratch] = process.argv.slice(2);
if (!exe || !scratch) {
  console.error("usage: node fit_page_test.mjs SKISKILL_EXE SCRATCH_DIR");
  process.exit(2);
}
let failures = 0;
function check(condition, what) {
  console.log((condition ? "ok   " : "FAIL ") + what);
  if (!condition) failures += 1;
}

fs.rmSync(scratch, { recursive: true, force: true });
fs.mkdirSync(scratch, { recursive: true });
// A short clip: 16 frames of a skier (enough for the background the refinement needs).
fs.writeFileSync(path.join(scratch, "clip.yaml"), "name: fit_clip\nduration_s: 0.5\nfps: 30\nseed: 5\n");
const render = spawnSync(exe, ["render", "clip.yaml", "--out", "clip", "--quiet"], { cwd: scratch });
if (render.status !== 0) {
  console.error("skiskill render failed:\n" + render.stderr);
  process.exit(1);
}

const server = spawn(exe, ["fit", "clip", "--out", "fitted", "--rough", "-5,0,0", "--serve", "--port", "0"],
                     { cwd: scratch });
let serverLog = "";
const url = await new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error("no address from skiskill fit:\n" + serverLog)), 30000);
  server.stdout.on("data", (chunk) => {
    serverLog += chunk;
    const match = /http:\/\/127\.0\.0\.1:\d+\//.exec(serverLog);
    if (match) { clearTimeout(timer); resolve(match[0]); }
  });
  server.stderr.on("data", (chunk) => { serverLog += chunk; });
  server.on("exit", (code) => reject(new Error("skiskill fit exited with " + code + ":\n" + serverLog)));
});
const exited = new Promise((resolve) => server.on("exit", (code) => resolve(code)));

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => check(false, "no error in the page: " + e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.fitState && window.fitState.version >= 1, null, { timeout: 30000 });
  const snapshot = () => page.evaluate(() => {
    const img = document.getElementById("view");
    const canvas = document.createElement("canvas");
    canvas.width = img.naturalWidth;
    canvas.height = img.naturalHeight;
    canvas.getContext("2d").drawImage(img, 0, 0);
    return canvas.toDataURL();
  });
  const waitForNewImage = (version) =>
    page.waitForFunction((v) => window.fitState.version > v && !window.fitState.busy, version, { timeout: 30000 });
  const state = () => page.evaluate(() => ({ pose: window.fitState.pose.slice(), version: window.fitState.version }));

  const first = await state();
  const image0 = await snapshot();
  check(first.pose.length === 22, "the page holds a 22-number pose");

  // Drag the pelvis 40 px to the right: image right is +y of W for this camera.
  const box = await page.locator("#view").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 40, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  await waitForNewImage(first.version);
  const dragged = await state();
  check(dragged.pose[1] > first.pose[1] + 0.05, `dragging right moved trunk.ty (${first.pose[1]} -> ${dragged.pose[1]})`);
  const image1 = await snapshot();
  check(image1 !== image0, "the overlay changed after the drag");

  // The right knee's slider to 0.9 rad.
  const started = Date.now();
  await page.locator("#dof-r_lower_leg\\.ry").evaluate((input) => {
    input.value = "0.9";
    input.dispatchEvent(new Event("input"));
  });
  await waitForNewImage(dragged.version);
  console.log(`the knee slider's image came back in ${Date.now() - started} ms`);
  const bent = await state();
  const knee = 17;  // r_lower_leg.ry in docs/contracts.md order
  check(Math.abs(bent.pose[knee] - 0.9) < 1e-9, "the knee slider set r_lower_leg.ry");
  check((await snapshot()) !== image1, "the overlay changed after the knee slider");

  // Bad requests: HTTP 400 with a message.
  const bad = await page.evaluate(async () => {
    const a = await fetch("/api/overlay.png?frame=0&pose=1,2");
    const b = await fetch("/api/move", { method: "POST",
                                        body: JSON.stringify({ pose: "x" + ",0".repeat(21), dx_px: 1 }) });
    const c = await fetch("/api/overlay.png?frame=999&pose=" + window.fitState.pose.join(","));
    const d = await fetch("/api/save", { method: "POST", body: "not json" });
    return [[a.status, (await a.json()).error], [b.status, (await b.json()).error],
            [c.status, (await c.json()).error], [d.status, (await d.json()).error]];
  });
  check(bad[0][0] === 400 && /22 comma-separated numbers/.test(bad[0][1]), "a short pose: 400 " + bad[0][1]);
  check(bad[1][0] === 400 && /not a finite number/.test(bad[1][1]), "a bad pose: 400 " + bad[1][1]);
  check(bad[2][0] === 400 && /past the clip's end/.test(bad[2][1]), "a frame past the end: 400 " + bad[2][1]);
  check(bad[3][0] === 400 && /not valid JSON/.test(bad[3][1]), "a body that is not JSON: 400 " + bad[3][1]);

  // Save, and read the saved pose back.
  await page.click("#save");
  await page.waitForFunction(() => window.fitState.saved, null, { timeout: 30000 });
  const csv = fs.readFileSync(path.join(scratch, "fitted", "init.csv"), "utf8").trim().split("\n");
  const header = csv[0].split(","), row = csv[1].split(",").map(Number);
  check(header[1 + knee] === "r_lower_leg.ry", "init.csv has docs/contracts.md's header");
  check(Math.abs(row[1 + knee] - 0.9) < 1e-9, "init.csv holds the knee as set");
  check(Math.abs(row[2] - bent.pose[1]) < 1e-9, "init.csv holds the dragged pelvis");

  // Refine: the dragged, bent pose is pulled back onto the skier.
  await page.click("#refine");
  await page.waitForFunction(() => window.fitState.refined && !window.fitState.busy, null, { timeout: 60000 });
  await waitForNewImage(bent.version);
  const refinement = await page.evaluate(() => window.fitState.refined);
  const refined = await state();
  check(refinement.silhouette_iou_after > refinement.silhouette_iou_before + 0.1,
        `refining raised the silhouette IoU (${refinement.silhouette_iou_before} -> ${refinement.silhouette_iou_after})`);
  check(refined.pose[1] < bent.pose[1] - 0.05, `refining pulled the pelvis back (trunk.ty ${bent.pose[1]} -> ${refined.pose[1]})`);
  check(/^refined: silhouette IoU/.test(await page.locator("#status").textContent()), "the page says how the refinement went");
  await page.evaluate(() => { window.fitState.saved = null; });
  await page.click("#save");
  await page.waitForFunction(() => window.fitState.saved, null, { timeout: 30000 });
  const fit = JSON.parse(fs.readFileSync(path.join(scratch, "fitted", "fit.json"), "utf8"));
  const saved = fs.readFileSync(path.join(scratch, "fitted", "init.csv"), "utf8").trim().split("\n")[1].split(",").map(Number);
  check(Math.abs(saved[2] - refined.pose[1]) < 1e-9, "init.csv holds the refined pose");
  check(fit.refinement && Math.abs(fit.refinement.moved["trunk.ty"] - (refined.pose[1] - bent.pose[1])) < 1e-9,
        "fit.json says how far the refinement moved the pose");
  check(fs.readdirSync(scratch).sort().join(",") === "clip,clip.yaml,fitted", "nothing written outside the output folder");

  await page.click("#quit");
  const code = await Promise.race([exited, new Promise((r) => setTimeout(() => r("timeout"), 20000))]);
  check(code === 0, "Quit stops skiskill fit with exit status 0 (" + code + ")");
} finally {
  await browser.close();
  if (server.exitCode === null) server.kill("SIGTERM");
}
console.log(failures ? `${failures} check(s) failed` : "every check passed");
process.exit(failures ? 1 : 0);
