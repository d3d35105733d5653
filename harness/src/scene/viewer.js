// pbrcheck's image comparison viewer: two of the GPU's, the reference's and the truth's images
// side by side (two-up), split by a slider (swipe), blended (onion skin), alternating (flicker)
// or subtracted (difference, by the compositor's difference blend); zoom with the wheel or the
// buttons, pan by dragging, and the values of the pixel under the cursor from pixels.js.
// Plain JavaScript, no network: the page works opened from disk.
"use strict";

// what went wrong on this page, for the self-test (#selftest) to report
const pageErrors = [];
window.addEventListener("error", e => pageErrors.push(String(e.message)));

(function () {
  const data = window.PBRCHECK;
  const W = data.width, H = data.height;
  const LAYERS = ["gpu", "reference", "truth"];
  const state = { mode: "swipe", a: "gpu", b: "reference", split: 0.5, zoom: 1, x: 0, y: 0, phase: 0 };
  for (const kv of location.hash.slice(1).split("&")) {
    const [k, v] = kv.split("=");
    if (k === "mode" && ["two-up", "swipe", "blend", "flicker", "difference"].includes(v)) state.mode = v;
    if ((k === "a" || k === "b") && LAYERS.includes(v)) state[k] = v;
    if (k === "split" && !isNaN(parseFloat(v))) state.split = Math.min(1, Math.max(0, parseFloat(v)));
    if (k === "phase") state.phase = v === "1" ? 1 : 0;
    if (k === "zoom" && !isNaN(parseFloat(v))) state.zoom = Math.min(64, Math.max(1, parseFloat(v)));
  }
  const flag = f => new RegExp("(^|&)" + f + "(&|$)").test(location.hash.slice(1));
  // #still: no flicker timer (a screenshot shows one phase); #only: the viewer alone
  const still = flag("still");
  if (flag("only")) document.body.classList.add("only");

  // 18 f32 per pixel: gpu rgb, reference rgb, truth rgb, truth's standard error rgb, envelope lo
  // rgb, envelope hi rgb (NaN where no object is seen); one byte of verdict bits per pixel. Each
  // is base64 of zlib of byte planes (viewer.rs, `pack`): inflated by the browser, regrouped.
  async function unpack(b64, width) {
    const packed = Uint8Array.from(atob(b64), c => c.charCodeAt(0));
    const stream = new Blob([packed]).stream().pipeThrough(new DecompressionStream("deflate"));
    const planes = new Uint8Array(await new Response(stream).arrayBuffer());
    const n = planes.length / width, out = new Uint8Array(planes.length);
    for (let k = 0; k < width; k++) {
      for (let i = 0; i < n; i++) out[width * i + k] = planes[k * n + i];
    }
    return out;
  }
  let values = null, verdicts = null;
  const ready = Promise.all([unpack(data.pixels, 4), unpack(data.verdicts, 1)]).then(([p, v]) => {
    values = new Float32Array(p.buffer);
    verdicts = v;
  }, e => pageErrors.push("pixels.js: " + e));

  const $ = id => document.getElementById(id);
  const stage = $("stage"), frame = $("frame"), left = $("layer-a"), right = $("layer-b");
  const pair = $("pair");

  function scale() {
    const fit = Math.min(stage.clientWidth / W, 1e9);
    return Math.max(fit, 1) * state.zoom;
  }

  function draw() {
    for (const b of document.querySelectorAll("[data-mode]")) {
      b.classList.toggle("on", b.dataset.mode === state.mode);
    }
    $("pick-a").value = state.a;
    $("pick-b").value = state.b;
    $("split").value = state.split;
    left.src = data.images[state.a];
    right.src = data.images[state.b];
    const s = scale();
    const twoUp = state.mode === "two-up";
    pair.style.display = twoUp ? "flex" : "none";
    frame.style.display = twoUp ? "none" : "block";
    stage.style.height = (H * s / state.zoom / (twoUp ? 2 : 1)) + "px";
    for (const [img, name] of [[$("two-a"), state.a], [$("two-b"), state.b]]) {
      img.src = data.images[name];
      img.style.width = (W * s / 2 - 2) + "px";
    }
    if (twoUp) return;
    frame.style.width = (W * s) + "px";
    frame.style.height = (H * s) + "px";
    frame.style.transform = "translate(" + state.x + "px," + state.y + "px)";
    right.style.opacity = 1;
    right.style.clipPath = "none";
    right.style.mixBlendMode = "normal";
    right.style.visibility = "visible";
    if (state.mode === "swipe") {
      right.style.clipPath = "inset(0 0 0 " + (100 * state.split) + "%)";
    } else if (state.mode === "blend") {
      right.style.opacity = state.split;
    } else if (state.mode === "flicker") {
      right.style.visibility = state.phase ? "visible" : "hidden";
    } else if (state.mode === "difference") {
      right.style.mixBlendMode = "difference";
    }
    $("caption").textContent = caption();
  }

  function caption() {
    const n = { gpu: "GPU", reference: "reference", truth: "truth" };
    switch (state.mode) {
      case "swipe": return n[state.a] + " left of the line, " + n[state.b] + " right of it";
      case "blend": return n[state.b] + " at " + Math.round(100 * state.split) + "% over " + n[state.a];
      case "flicker": return (state.phase ? n[state.b] : n[state.a]) + " (alternating)";
      case "difference": return "|" + n[state.a] + " − " + n[state.b] + "| of the previews";
      default: return "";
    }
  }

  function fmt(x) {
    if (!isFinite(x)) return String(x);
    const a = Math.abs(x);
    return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(4) : x.toPrecision(6);
  }
  function rgb(k, i) {
    return [0, 1, 2].map(c => fmt(values[18 * i + 3 * k + c])).join(", ");
  }

  function readout(px, py) {
    const out = $("readout");
    if (px < 0 || py < 0 || px >= W || py >= H) { out.textContent = ""; return; }
    if (!values) { out.textContent = "(the pixels' values are still loading)"; return; }
    const i = py * W + px;
    if (isNaN(values[18 * i])) { out.textContent = "(" + px + ", " + py + "): no object"; return; }
    const v = verdicts[i];
    const names = ["conformance", "correctness", "stability judged", "stable"];
    const flags = names.map((n, b) => n + " " + ((v >> b) & 1 ? "yes" : "no"));
    const env = [0, 1, 2].map(c => "[" + fmt(values[18 * i + 12 + c]) + ", " + fmt(values[18 * i + 15 + c]) + "]").join(" ");
    out.textContent =
      "pixel (" + px + ", " + py + ")\n" +
      "GPU        " + rgb(0, i) + "\n" +
      "reference  " + rgb(1, i) + "\n" +
      "truth      " + rgb(2, i) + "  ± " + rgb(3, i) + "\n" +
      "envelope   " + env + "\n" +
      flags.join(", ") + "\n" +
      "pbrcheck render " + data.scene + " --size " + W + " " + H + " --pixel " + px + "," + py;
  }

  stage.addEventListener("mousemove", e => {
    const r = (state.mode === "two-up" ? e.target : frame).getBoundingClientRect();
    const s = r.width / W;
    readout(Math.floor((e.clientX - r.left) / s), Math.floor((e.clientY - r.top) / s));
  });
  stage.addEventListener("wheel", e => {
    e.preventDefault();
    state.zoom = Math.min(64, Math.max(1, state.zoom * (e.deltaY < 0 ? 1.25 : 0.8)));
    draw();
  }, { passive: false });
  let drag = null;
  stage.addEventListener("mousedown", e => { drag = [e.clientX - state.x, e.clientY - state.y]; });
  window.addEventListener("mouseup", () => { drag = null; });
  window.addEventListener("mousemove", e => {
    if (drag) { state.x = e.clientX - drag[0]; state.y = e.clientY - drag[1]; draw(); }
  });
  for (const b of document.querySelectorAll("[data-mode]")) {
    b.addEventListener("click", () => { state.mode = b.dataset.mode; draw(); });
  }
  $("pick-a").addEventListener("change", e => { state.a = e.target.value; draw(); });
  $("pick-b").addEventListener("change", e => { state.b = e.target.value; draw(); });
  $("split").addEventListener("input", e => { state.split = parseFloat(e.target.value); draw(); });
  $("zoom-in").addEventListener("click", () => { state.zoom = Math.min(64, state.zoom * 2); draw(); });
  $("zoom-out").addEventListener("click", () => { state.zoom = Math.max(1, state.zoom / 2); draw(); });
  $("zoom-fit").addEventListener("click", () => { state.zoom = 1; state.x = state.y = 0; draw(); });
  if (!still) {
    setInterval(() => { if (state.mode === "flicker") { state.phase ^= 1; draw(); } }, 600);
  }
  window.addEventListener("resize", draw);
  draw();

  // #selftest: after loading, whether every image decoded, and whether each mode sets the
  // layers differently; written into the page as JSON for a headless browser to read
  if (flag("selftest")) {
    window.addEventListener("load", async () => {
      await ready;
      const undecoded = [...document.images]
        .filter(i => i.getAttribute("src") && !(i.complete && i.naturalWidth > 0))
        .map(i => i.getAttribute("src"));
      const looks = new Set();
      const kept = Object.assign({}, state);
      for (const m of ["two-up", "swipe", "blend", "flicker", "difference"]) {
        Object.assign(state, { mode: m, phase: 1, split: 0.3 });
        draw();
        looks.add([pair.style.display, right.style.clipPath, right.style.opacity,
                   right.style.visibility, right.style.mixBlendMode].join("|"));
      }
      Object.assign(state, kept);
      draw();
      readout(Math.floor(W / 2), Math.floor(H * 0.8));
      const out = document.createElement("pre");
      out.id = "selftest";
      out.textContent = JSON.stringify({ errors: pageErrors, undecoded, modes: looks.size,
                                         readout: $("readout").textContent });
      document.body.appendChild(out);
    });
  }
})();
