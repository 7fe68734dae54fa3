// fxtool preview, part 1 of 4: page messages, matrices (conventions.py's), the view state, the WebGL context.
// Hand-written for fxtool (MIT, as fxtool); the four parts run as one function's body (page.py wraps them).
  const DATA = JSON.parse(document.getElementById("fx-data").textContent);
  const CONFIG = JSON.parse(document.getElementById("fx-config").textContent);
  const query = new URLSearchParams(location.search);
  const STORE_KEY = "fxtool-preview:" + DATA.effect;

  // ------------------------------------------------------------------ page messages
  const api = { ready: false, errors: [], notes: [], frames: 0, webgl: 0, renderer: "", drawn: [] };
  window.fxPreview = api;
  function message(kind, text) {
    const list = kind === "error" ? api.errors : api.notes;
    if (list.indexOf(text) >= 0) return;
    list.push(text);
    const pre = document.createElement("pre");
    pre.className = kind;
    pre.textContent = text;
    document.getElementById("messages").appendChild(pre);
    if (kind === "error") console.error("fxtool preview: " + text);
  }

  // ------------------------------------------------------------------ matrices (row vectors, as D3D and conventions.py)
  function identity() { return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]; }
  function mul(a, b) {
    const m = [];
    for (let i = 0; i < 4; i++) {
      m.push([0, 0, 0, 0]);
      for (let j = 0; j < 4; j++) for (let k = 0; k < 4; k++) m[i][j] += a[i][k] * b[k][j];
    }
    return m;
  }
  function transpose(a) { return a[0].map((_, j) => a.map(r => r[j])); }
  function inverse(a) {
    const n = 4, m = a.map((r, i) => r.concat(identity()[i]));
    for (let c = 0; c < n; c++) {
      let p = c;
      for (let r = c + 1; r < n; r++) if (Math.abs(m[r][c]) > Math.abs(m[p][c])) p = r;
      [m[c], m[p]] = [m[p], m[c]];
      const d = m[c][c] || 1e-30;
      for (let j = 0; j < 2 * n; j++) m[c][j] /= d;
      for (let r = 0; r < n; r++) {
        if (r === c) continue;
        const f = m[r][c];
        for (let j = 0; j < 2 * n; j++) m[r][j] -= f * m[c][j];
      }
    }
    return m.map(r => r.slice(n));
  }
  const sub = (a, b) => a.map((x, i) => x - b[i]);
  const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const normalize = a => { const l = Math.hypot(...a); return a.map(x => x / l); };
  function lookAtLH(eye, at) {  // conventions.look_at_lh
    const z = normalize(sub(at, eye)), x = normalize(cross([0, 1, 0], z)), y = cross(z, x);
    return [[x[0], y[0], z[0], 0], [x[1], y[1], z[1], 0], [x[2], y[2], z[2], 0],
            [-dot(x, eye), -dot(y, eye), -dot(z, eye), 1]];
  }
  function perspectiveFovLH(fovY, aspect, zn, zf) {  // conventions.perspective_fov_lh
    const ys = 1 / Math.tan(fovY / 2);
    return [[ys / aspect, 0, 0, 0], [0, ys, 0, 0], [0, 0, zf / (zf - zn), 1], [0, 0, -zn * zf / (zf - zn), 0]];
  }
  function standardMatrices(mesh, width, height, cam) {  // conventions.standard_matrices
    let world = identity(), view = identity(), proj = identity();
    if (mesh !== "quad") {
      view = lookAtLH(cam.eye, cam.at);
      proj = perspectiveFovLH(DATA.camera.fov_y_degrees * Math.PI / 180, width / height,
                              DATA.camera.z_near, DATA.camera.z_far);
    }
    const m = { WORLD: world, VIEW: view, PROJECTION: proj, WORLDVIEW: mul(world, view),
                VIEWPROJECTION: mul(view, proj), WORLDVIEWPROJECTION: mul(mul(world, view), proj) };
    for (const k of Object.keys(m)) {
      const inv = inverse(m[k]);
      m[k + "INVERSE"] = inv;
      m[k + "TRANSPOSE"] = transpose(m[k]);
      m[k + "INVERSETRANSPOSE"] = transpose(inv);
    }
    return m;
  }

  // ------------------------------------------------------------------ state
  const saved = JSON.parse(sessionStorage.getItem(STORE_KEY) || "null");
  const eye0 = DATA.camera.eye_world;
  const dist0 = Math.hypot(...eye0);
  const state = {
    technique: DATA.technique || initialTechnique(), pass: "", mesh: query.get("mesh") || DATA.mesh,
    yaw: Math.atan2(eye0[0], eye0[2]), pitch: Math.asin(eye0[1] / dist0), distance: dist0,
    values: Object.assign({}, DATA.values), t0: performance.now(),
  };
  // --serve reloads the page when the effect changes: what the user set survives that (the same tab, the same
  // command line); a page opened anew starts from what the command line gave it
  const ORIGIN = JSON.stringify([DATA.values, DATA.camera, DATA.technique, DATA.mesh]);
  if (saved && CONFIG.reload_url && saved.origin === ORIGIN) Object.assign(state, saved.state);
  const frozenTime = query.has("time") ? parseFloat(query.get("time")) : null;
  function camera() {
    const c = Math.cos(state.pitch);
    return { eye: [state.distance * Math.sin(state.yaw) * c, state.distance * Math.sin(state.pitch),
                   state.distance * Math.cos(state.yaw) * c], at: DATA.camera.at_world };
  }
  function initialTechnique() {  // the effect's Script `Technique=A?B:C`: the first that exists
    for (const cmd of DATA.script || []) {
      if (String(cmd.command).toLowerCase() !== "technique") continue;
      const names = String(cmd.value).split(/[?:]/).map(s => s.trim());
      const found = names.find(n => DATA.techniques.some(t => t.name === n));
      if (found) return found;
    }
    return DATA.techniques.length ? DATA.techniques[0].name : "";
  }

  // ------------------------------------------------------------------ context
  const canvas = document.getElementById("canvas");
  const size = (query.get("size") || DATA.size.join("x")).split("x").map(Number);
  canvas.width = size[0];
  canvas.height = size[1];
  document.getElementById("view").style.width = size[0] + "px";  // messages wrap under the canvas
  const attrs = { antialias: false, alpha: false, depth: true, stencil: true, preserveDrawingBuffer: true,
                  premultipliedAlpha: false };
  let gl = query.get("webgl") === "1" ? null : canvas.getContext("webgl2", attrs);
  api.webgl = gl ? 2 : 0;
  if (!gl) {
    gl = canvas.getContext("webgl", attrs);
    api.webgl = gl ? 1 : 0;
  }
  const TARGET = api.webgl === 2 ? "300es" : "100es";
  if (gl) {
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    api.renderer = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    gl.getExtension("OES_element_index_uint");
    api.minmax = api.webgl === 2 || !!gl.getExtension("EXT_blend_minmax");
    if (api.webgl === 1) gl.getExtension("OES_standard_derivatives");
  }

  function b64(text, Kind) {
    const bin = atob(text), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Kind(bytes.buffer);
  }

