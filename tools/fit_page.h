// The page `skiskill fit --serve` serves: one self-contained HTML file (no network, no build step).
// It asks the server for the session (/api/session), draws the frame with the model's outline
// (/api/overlay.png, rendered by skiskill itself), moves the pelvis through /api/move (drag: in the
// image; wheel: in depth), refines it against the frame's silhouette through /api/refine (the
// tracker's hand-fit refinement), and saves through /api/save. window.fitState exposes the pose and a
// version number that grows with every image shown, for the browser test.
#pragma once

namespace skiskill {

inline constexpr const char* kFitPageHtml = R"html(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>skiskill fit</title>
<style>
  body { font: 13px system-ui, sans-serif; margin: 12px; display: flex; gap: 16px; }
  #left { flex: none; }
  #view { cursor: move; border: 1px solid #888; display: block; user-select: none; }
  #panel { flex: 1; max-height: 95vh; overflow-y: auto; min-width: 340px; }
  fieldset { margin: 0 0 8px 0; border: 1px solid #ccc; }
  legend { font-weight: 600; }
  label { display: grid; grid-template-columns: 120px 1fr 64px; gap: 6px; align-items: center; }
  output { text-align: right; font-variant-numeric: tabular-nums; }
  #status { margin-top: 6px; min-height: 1.5em; }
  #status.error { color: #b00; }
  button { margin-right: 6px; }
</style>
</head>
<body>
<div id="left">
  <img id="view" alt="the frame with the model's outline" draggable="false">
  <div>
    <label>frame <input id="frame" type="range" min="0" value="0"> <output id="frame_value"></output></label>
    <button id="refine">Refine</button>
    <button id="save">Save init.csv</button>
    <button id="quit">Quit</button>
  </div>
  <div id="status">drag the pelvis in the image; the wheel moves it nearer or farther</div>
</div>
<div id="panel"></div>
<script>
"use strict";
const state = { pose: [], frame: 0, version: 0, dofs: [], busy: false, again: false };
window.fitState = state;
const view = document.getElementById("view");
const status = document.getElementById("status");
const inputs = [];

function say(text, error) {
  status.textContent = text;
  status.className = error ? "error" : "";
}

async function call(path, body) {
  const response = await fetch(path, body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  const json = await response.json();
  if (!response.ok) throw new Error(json.error || response.statusText);
  return json;
}

// One image request at a time; a change while one is in flight asks for one more afterwards.
async function redraw() {
  if (state.busy) { state.again = true; return; }
  state.busy = true;
  try {
    do {
      state.again = false;
      const url = "/api/overlay.png?frame=" + state.frame + "&pose=" + state.pose.join(",");
      const response = await fetch(url);
      if (!response.ok) { say((await response.json()).error, true); break; }
      const blob = await response.blob();
      const old = view.src;
      view.src = URL.createObjectURL(blob);
      await view.decode();
      if (old) URL.revokeObjectURL(old);
      state.version += 1;
      view.dataset.version = state.version;
    } while (state.again);
  } finally {
    state.busy = false;
  }
}

function shown(d) {
  const dof = state.dofs[d];
  return dof.translation ? state.pose[d].toFixed(3) + " m"
                         : (state.pose[d] * 180 / Math.PI).toFixed(1) + "\u00b0";
}

function syncInputs() {
  for (const { d, input, output } of inputs) {
    input.value = state.pose[d];
    output.textContent = shown(d);
  }
}

function setPose(text) {
  state.pose = text.split(",").map(Number);
  syncInputs();
  redraw();
}

async function move(dx, dy, depth) {
  try {
    const reply = await call("/api/move",
                             { pose: state.pose.join(","), dx_px: dx, dy_px: dy, depth_m: depth });
    setPose(reply.pose);
  } catch (e) { say(e.message, true); }
}

function buildPanel() {
  const panel = document.getElementById("panel");
  const groups = new Map();
  state.dofs.forEach((dof, d) => {
    const part = dof.name.split(".")[0];
    if (!groups.has(part)) {
      const set = document.createElement("fieldset");
      const legend = document.createElement("legend");
      legend.textContent = part.replace(/_/g, " ");
      set.appendChild(legend);
      panel.appendChild(set);
      groups.set(part, set);
    }
    const label = document.createElement("label");
    const name = document.createElement("span");
    name.textContent = dof.name.split(".")[1];
    const input = document.createElement("input");
    input.type = "range";
    input.id = "dof-" + dof.name;
    input.min = dof.lower;
    input.max = dof.upper;
    input.step = dof.translation ? 0.005 : 0.0025;
    const output = document.createElement("output");
    input.addEventListener("input", () => {
      state.pose[d] = Number(input.value);
      output.textContent = shown(d);
      redraw();
    });
    label.append(name, input, output);
    groups.get(part).appendChild(label);
    inputs.push({ d, input, output });
  });
}

let drag = null;
view.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY }; e.preventDefault(); });
window.addEventListener("mouseup", (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  drag = null;
  if (dx !== 0 || dy !== 0) move(dx, dy, 0);
});
view.addEventListener("wheel", (e) => { e.preventDefault(); move(0, 0, e.deltaY > 0 ? 0.1 : -0.1); },
                      { passive: false });

document.getElementById("frame").addEventListener("input", (e) => {
  state.frame = Number(e.target.value);
  document.getElementById("frame_value").textContent = state.frame;
  redraw();
});
// What a refinement moved: the DOFs that moved more than 0.5 deg or 5 mm, largest first.
function movedText(moved) {
  const rows = [];
  state.dofs.forEach((dof, d) => {
    const value = moved[dof.name];
    const size = dof.translation ? Math.abs(value) / 0.005 : Math.abs(value) * 180 / Math.PI / 0.5;
    if (size < 1) return;
    rows.push([size, dof.name + " " + (dof.translation ? (value * 100).toFixed(1) + " cm"
                                                        : (value * 180 / Math.PI).toFixed(1) + "\u00b0")]);
  });
  rows.sort((a, b) => b[0] - a[0]);
  return rows.length ? rows.map((r) => r[1]).join(", ") : "nothing moved";
}

function iouText(iou) { return iou === null ? "-" : iou.toFixed(2); }

document.getElementById("refine").addEventListener("click", async () => {
  say("refining against the frame's silhouette ...");
  try {
    const reply = await call("/api/refine", { pose: state.pose.join(","), frame: state.frame });
    state.refined = reply;
    setPose(reply.pose);
    say("refined: silhouette IoU " + iouText(reply.silhouette_iou_before) + " \u2192 " +
        iouText(reply.silhouette_iou_after) + "; moved " + movedText(reply.moved) +
        (reply.undetermined_by_silhouette && reply.undetermined_by_silhouette.length
             ? ". Not determined by the silhouette (set by eye): " +
                   reply.undetermined_by_silhouette.join(", ")
             : "") +
        (reply.unchecked_likely_off
             ? ". The checked angles moved " + reply.hand_fit_error_rms_deg.toFixed(1) +
                   "\u00b0 RMS: the start was at least that far off, and the unchecked ones " +
                   "likely are too"
             : "") +
        (reply.moved_unchecked && reply.moved_unchecked.length
             ? ". Moved further than the silhouette can check (guesses: set them by eye): " +
                   reply.moved_unchecked.join(", ")
             : "") +
        (reply.hand_fit_unverified
             ? ". The silhouette checks too few joint angles to tell how far off the start " +
                   "was: check the fit by eye"
             : "") +
        (reply.texture_plain
             ? ". The suit is too plain to track (texture " + reply.texture_std_grey.toFixed(1) +
                   " grey SD): what the silhouette does not determine may drift, and the " +
                   "track will be weak"
             : ""));
  } catch (e) { say(e.message, true); }
});
document.getElementById("save").addEventListener("click", async () => {
  try {
    const reply = await call("/api/save", { pose: state.pose.join(",") });
    state.saved = reply.path;
    say("saved " + reply.path);
  } catch (e) { say(e.message, true); }
});
document.getElementById("quit").addEventListener("click", async () => {
  await call("/api/quit", {});
  say("the server has stopped; close this page");
});

(async () => {
  try {
    const session = await call("/api/session");
    state.dofs = session.dofs;
    state.frame = session.frame;
    const frame = document.getElementById("frame");
    frame.max = Math.max(0, session.frames - 1);
    frame.value = session.frame;
    document.getElementById("frame_value").textContent = session.frame;
    view.width = session.width;
    view.height = session.height;
    buildPanel();
    setPose(session.pose);
  } catch (e) { say(e.message, true); }
})();
</script>
</body>
</html>
)html";

}  // namespace skiskill
