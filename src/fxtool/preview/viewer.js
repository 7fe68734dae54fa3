// fxtool preview viewer: draws an effect's passes from fxtool's GLSL ES output and reflection with WebGL 2
// (300es), else WebGL 1 (100es). Hand-written for fxtool (MIT, as fxtool). The scene (camera, light and semantic
// bindings) mirrors src/fxtool/run/conventions.py so that the page draws what `fxtool render` draws.
"use strict";
(function () {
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

  // ------------------------------------------------------------------ meshes
  const meshes = {};
  function mesh(name) {
    if (meshes[name]) return meshes[name];
    const src = DATA.meshes[name], out = { count: src.count, buffers: {} };
    for (const [sem, a] of Object.entries(src.attributes)) {
      const buf = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buf);
      const data = b64(a.data, Float32Array);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      out.buffers[sem] = { buf: buf, size: a.size, data: data };
    }
    out.indices = b64(src.indices, Uint16Array);
    out.ibo = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, out.ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, out.indices, gl.STATIC_DRAW);
    meshes[name] = out;
    return out;
  }

  // ------------------------------------------------------------------ programs
  function compile(type, source, what) {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
      throw new Error(DATA.effect + ": error: WebGL cannot compile the " + what + " shader:\n" +
                      gl.getShaderInfoLog(s));
    }
    return s;
  }
  const programs = {};
  function program(tech, pass) {
    const key = tech.name + "\u0000" + pass.name;
    if (key in programs) return programs[key];
    let out = null;
    const src = pass.programs[TARGET];
    const where = "technique " + tech.name + ", pass " + pass.name;
    if (src.error) {
      message("error", where + " cannot be drawn with WebGL " + api.webgl + " (" + TARGET + "):\n" + src.error);
    } else {
      try {
        const p = gl.createProgram();
        gl.attachShader(p, compile(gl.VERTEX_SHADER, src.vertex, "vertex"));
        gl.attachShader(p, compile(gl.FRAGMENT_SHADER, src.fragment, "fragment"));
        for (const a of src.reflection.attributes) gl.bindAttribLocation(p, a.location, a.name);
        gl.linkProgram(p);
        if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
          throw new Error(DATA.effect + ": error: WebGL cannot link " + where + ":\n" + gl.getProgramInfoLog(p));
        }
        out = { prog: p, refl: src.reflection, uniforms: activeUniforms(p) };
      } catch (e) {
        message("error", where + ": " + e.message);
      }
    }
    programs[key] = out;
    return out;
  }
  function activeUniforms(p) {
    const out = {};
    const n = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS);
    for (let i = 0; i < n; i++) {
      const u = gl.getActiveUniform(p, i);
      out[u.name.replace(/\[0\]$/, "")] = { loc: gl.getUniformLocation(p, u.name), size: u.size, type: u.type };
    }
    return out;
  }

  // ------------------------------------------------------------------ uniform values
  function hlslShape(hlslType) {  // "float3x4[2]" -> {rows: 3, cols: 4}; "float3" -> {rows: 0, cols: 3}
    const m = /^[a-z_0-9]*?(\d)?(?:x(\d))?(\[|$)/i.exec(String(hlslType).replace(/^(min16|min10|min12)/, ""));
    if (!m || !m[1]) return { rows: 0, cols: 1 };
    return m[2] ? { rows: +m[1], cols: +m[2] } : { rows: 0, cols: +m[1] };
  }
  function flat(v) { return Array.isArray(v) ? v.flatMap(flat) : [typeof v === "boolean" ? +v : v]; }
  function lightValue(b, n, value, mats) {  // conventions._light_value
    const dir = b.kind === "directional";
    let v = value.slice(0, 3).concat([dir ? 0 : 1]);
    const to = { world: null, view: "VIEW", object: "WORLDINVERSE" }[b.space];
    if (to) v = [0, 1, 2, 3].map(j => v.reduce((s, x, i) => s + x * mats[to][i][j], 0));
    if (dir && n === 4) v[3] = 0;
    return v.slice(0, n);
  }
  function bindingValue(name, u, scene) {  // conventions.evaluate, with the widgets' values over the defaults
    const b = DATA.bindings[name];
    const shape = hlslShape(u.hlsl_type), n = shape.rows ? 16 : shape.cols;
    if (b && b.semantic) {
      const m = scene.mats[b.semantic];
      return m.slice(0, shape.rows || 4).map(r => r.slice(0, shape.cols || 4));
    }
    if (b && b.camera) return scene.cam.eye.concat([1]).slice(0, n);
    if (b && b.light) return lightValue(b, n, state.values[name] || b.value_world, scene.mats);
    if (b && b.time) return n > 1 ? new Array(n).fill(scene.time) : scene.time;
    if (b && b.viewport) {
      const v = [scene.width, scene.height, 1 / scene.width, 1 / scene.height];
      return n > 1 ? v.slice(0, n) : v[0];
    }
    if (name in state.values) return state.values[name];
    if (b && "value" in b) return b.value;
    return u["default"];
  }
  function columnsOf(data, shape) {  // layout "columns": each HLSL matrix's columns in order (mesa.upload_uniforms)
    const out = [], r = shape.rows, c = shape.cols;
    for (let base = 0; base + r * c <= data.length; base += r * c) {
      for (let j = 0; j < c; j++) for (let i = 0; i < r; i++) out.push(data[base + i * c + j]);
    }
    return out;
  }
  const COMPONENTS = {};
  function components(type) {
    if (!Object.keys(COMPONENTS).length) {
      const t = (names, n) => { for (const x of names) if (gl[x] !== undefined) COMPONENTS[gl[x]] = n; };
      t(["FLOAT", "INT", "BOOL", "UNSIGNED_INT"], 1);
      t(["FLOAT_VEC2", "INT_VEC2", "BOOL_VEC2", "UNSIGNED_INT_VEC2"], 2);
      t(["FLOAT_VEC3", "INT_VEC3", "BOOL_VEC3", "UNSIGNED_INT_VEC3"], 3);
      t(["FLOAT_VEC4", "INT_VEC4", "BOOL_VEC4", "UNSIGNED_INT_VEC4", "FLOAT_MAT2"], 4);
      t(["FLOAT_MAT3"], 9);
      t(["FLOAT_MAT4"], 16);
      t(["FLOAT_MAT2x3", "FLOAT_MAT3x2"], 6);
      t(["FLOAT_MAT2x4", "FLOAT_MAT4x2"], 8);
      t(["FLOAT_MAT3x4", "FLOAT_MAT4x3"], 12);
    }
    return COMPONENTS[type] || 0;
  }
  function upload(info, data) {
    const want = components(info.type) * info.size;
    if (!want) return false;
    data = data.slice(0, want);
    while (data.length < want) data.push(0);
    const T = info.type, L = info.loc;
    const f = new Float32Array(data), i = new Int32Array(data.map(x => Math.trunc(x)));
    const calls = {
      FLOAT: () => gl.uniform1fv(L, f), FLOAT_VEC2: () => gl.uniform2fv(L, f), FLOAT_VEC3: () => gl.uniform3fv(L, f),
      FLOAT_VEC4: () => gl.uniform4fv(L, f), INT: () => gl.uniform1iv(L, i), INT_VEC2: () => gl.uniform2iv(L, i),
      INT_VEC3: () => gl.uniform3iv(L, i), INT_VEC4: () => gl.uniform4iv(L, i), BOOL: () => gl.uniform1iv(L, i),
      BOOL_VEC2: () => gl.uniform2iv(L, i), BOOL_VEC3: () => gl.uniform3iv(L, i), BOOL_VEC4: () => gl.uniform4iv(L, i),
      UNSIGNED_INT: () => gl.uniform1uiv(L, new Uint32Array(i)), FLOAT_MAT2: () => gl.uniformMatrix2fv(L, false, f),
      FLOAT_MAT3: () => gl.uniformMatrix3fv(L, false, f), FLOAT_MAT4: () => gl.uniformMatrix4fv(L, false, f),
      FLOAT_MAT2x3: () => gl.uniformMatrix2x3fv(L, false, f), FLOAT_MAT3x2: () => gl.uniformMatrix3x2fv(L, false, f),
      FLOAT_MAT2x4: () => gl.uniformMatrix2x4fv(L, false, f), FLOAT_MAT4x2: () => gl.uniformMatrix4x2fv(L, false, f),
      FLOAT_MAT3x4: () => gl.uniformMatrix3x4fv(L, false, f), FLOAT_MAT4x3: () => gl.uniformMatrix4x3fv(L, false, f),
    };
    for (const [k, call] of Object.entries(calls)) if (gl[k] !== undefined && gl[k] === T) { call(); return true; }
    return false;
  }
  function setUniforms(p, scene) {
    for (const u of p.refl.uniforms) {
      if (u.upload === false || !(u.glsl_name in p.uniforms)) continue;
      const v = bindingValue(u.name, u, scene);
      if (v === null || v === undefined) continue;
      let data = flat(v);
      if (u.layout === "columns") data = columnsOf(data, hlslShape(u.hlsl_type));
      upload(p.uniforms[u.glsl_name], data);
    }
  }

  // ------------------------------------------------------------------ textures and render targets
  const textures = {};
  const WRAP = { wrap: "REPEAT", clamp: "CLAMP_TO_EDGE", border: "CLAMP_TO_EDGE", mirror: "MIRRORED_REPEAT",
                 mirroronce: "MIRRORED_REPEAT" };
  function samplerTexture(name) {
    if (name in textures) return textures[name];
    const t = DATA.textures[name];
    if (!t) return (textures[name] = null);
    const tex = gl.createTexture();
    const data = b64(t.rgba8, Uint8Array);
    let bind = gl.TEXTURE_2D;
    if (t.dim === "CUBE") {
      bind = gl.TEXTURE_CUBE_MAP;
      gl.bindTexture(bind, tex);
      const face = t.width * t.height * 4;
      for (let i = 0; i < 6; i++) {
        gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + i, 0, gl.RGBA, t.width, t.height, 0, gl.RGBA,
                      gl.UNSIGNED_BYTE, data.subarray(i * face, (i + 1) * face));
      }
    } else if (t.dim === "3D" && api.webgl === 2) {
      bind = gl.TEXTURE_3D;
      gl.bindTexture(bind, tex);
      gl.texImage3D(bind, 0, gl.RGBA8, t.width, t.height, t.depth, 0, gl.RGBA, gl.UNSIGNED_BYTE, data);
    } else {
      gl.bindTexture(bind, tex);
      gl.texImage2D(bind, 0, gl.RGBA, t.width, t.height * (t.dim === "3D" ? t.depth : 1), 0, gl.RGBA,
                    gl.UNSIGNED_BYTE, data);
      if (t.url) {  // a ResourceName image next to the effect: replaces the checker once decoded
        const img = new Image();
        img.onload = () => {
          gl.bindTexture(gl.TEXTURE_2D, tex);
          gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, gl.RGBA, gl.UNSIGNED_BYTE, img);
          entry.width = img.width;
          entry.height = img.height;
          requestDraw();
        };
        img.src = t.url;
      }
    }
    const entry = { tex: tex, bind: bind, width: t.width, height: t.height };
    return (textures[name] = entry);
  }
  function applySampler(entry, states) {
    const st = {};
    for (const [k, v] of Object.entries(states || {})) st[k.toLowerCase()] = String(v).toLowerCase();
    const mag = st.magfilter || st.minfilter || "point";
    const linear = /linear|anisotropic|gaussian|pyramidal/.test(mag);
    const pow2 = x => (x & (x - 1)) === 0;
    const npot1 = api.webgl === 1 && !(pow2(entry.width) && pow2(entry.height));
    gl.texParameteri(entry.bind, gl.TEXTURE_MIN_FILTER, linear ? gl.LINEAR : gl.NEAREST);
    gl.texParameteri(entry.bind, gl.TEXTURE_MAG_FILTER, linear ? gl.LINEAR : gl.NEAREST);
    const axes = [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T].concat(entry.bind === gl.TEXTURE_3D ? [gl.TEXTURE_WRAP_R] : []);
    axes.forEach((axis, i) => {
      const mode = entry.bind === gl.TEXTURE_CUBE_MAP || npot1 ? "CLAMP_TO_EDGE" :
        WRAP[st["address" + "uvw"[i]] || "wrap"] || "REPEAT";
      gl.texParameteri(entry.bind, axis, gl[mode]);
    });
  }
  const targets = {}, framebuffers = {};
  function targetSize(name) {
    const t = DATA.render_targets[name];
    if (t && Array.isArray(t.dimensions)) return [t.dimensions[0] | 0, t.dimensions[1] | 0];
    const r = t && Array.isArray(t.ratio) ? t.ratio : [1, 1];
    return [Math.max(1, Math.round(canvas.width * r[0])), Math.max(1, Math.round(canvas.height * r[1]))];
  }
  function renderTarget(name) {
    if (targets[name]) return targets[name];
    const t = DATA.render_targets[name], [w, h] = targetSize(name);
    const out = { width: w, height: h, bind: gl.TEXTURE_2D };
    if (t.depth) {
      out.rb = gl.createRenderbuffer();
      gl.bindRenderbuffer(gl.RENDERBUFFER, out.rb);
      gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_STENCIL, w, h);
    } else {
      out.tex = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, out.tex);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, w, h, 0, gl.RGBA, gl.UNSIGNED_BYTE, null);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    }
    return (targets[name] = out);
  }
  function bindTargets(color, depth) {  // "" color: the canvas (and its own depth buffer)
    if (!color) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.viewport(0, 0, canvas.width, canvas.height);
      return [canvas.width, canvas.height];
    }
    const key = color + "\u0000" + (depth || "");
    const c = renderTarget(color);
    if (!framebuffers[key]) {
      const fb = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, c.tex, 0);
      let rb = depth && DATA.render_targets[depth] && renderTarget(depth).rb;
      if (rb && (targets[depth].width !== c.width || targets[depth].height !== c.height)) rb = null;
      if (!rb) {  // a depth buffer of the colour target's size (D3D needs one no smaller than the target)
        rb = gl.createRenderbuffer();
        gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
        gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_STENCIL, c.width, c.height);
      }
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.RENDERBUFFER, rb);
      framebuffers[key] = fb;
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffers[key]);
    gl.viewport(0, 0, c.width, c.height);
    return [c.width, c.height];
  }
  function bindSamplers(p, boundColor) {
    for (const s of p.refl.samplers) {
      const info = p.uniforms[s.glsl_name];
      if (!info) continue;
      gl.activeTexture(gl.TEXTURE0 + s.unit);
      let entry = null;
      if (s.texture && DATA.render_targets[s.texture] && !DATA.render_targets[s.texture].depth) {
        entry = s.texture === boundColor ? null : renderTarget(s.texture);  // never sample the target drawn into
      } else {
        entry = samplerTexture(s.name);
      }
      if (entry) {
        gl.bindTexture(entry.bind, entry.tex);
        applySampler(entry, s.states);
      }
      gl.uniform1i(info.loc, s.unit);
    }
  }

  // ------------------------------------------------------------------ render states (D3D9 -> WebGL)
  const BLEND = { zero: "ZERO", one: "ONE", srccolor: "SRC_COLOR", invsrccolor: "ONE_MINUS_SRC_COLOR",
                  srcalpha: "SRC_ALPHA", invsrcalpha: "ONE_MINUS_SRC_ALPHA", destalpha: "DST_ALPHA",
                  invdestalpha: "ONE_MINUS_DST_ALPHA", destcolor: "DST_COLOR", invdestcolor: "ONE_MINUS_DST_COLOR",
                  srcalphasat: "SRC_ALPHA_SATURATE", blendfactor: "CONSTANT_COLOR",
                  invblendfactor: "ONE_MINUS_CONSTANT_COLOR" };
  const BLEND_NUM = [null, "zero", "one", "srccolor", "invsrccolor", "srcalpha", "invsrcalpha", "destalpha",
                     "invdestalpha", "destcolor", "invdestcolor", "srcalphasat"];
  const BLENDOP = { add: "FUNC_ADD", subtract: "FUNC_SUBTRACT", revsubtract: "FUNC_REVERSE_SUBTRACT", min: "MIN",
                    max: "MAX" };
  const FUNC = { never: "NEVER", less: "LESS", equal: "EQUAL", lessequal: "LEQUAL", greater: "GREATER",
                 notequal: "NOTEQUAL", greaterequal: "GEQUAL", always: "ALWAYS" };
  const FUNC_NUM = [null, "never", "less", "equal", "lessequal", "greater", "notequal", "greaterequal", "always"];
  const HANDLED = ["alphablendenable", "srcblend", "destblend", "blendop", "zenable", "zwriteenable", "zfunc",
                   "cullmode", "colorwriteenable", "separatealphablendenable", "srcblendalpha", "destblendalpha",
                   "blendopalpha", "blendfactor"];
  function stateValue(v) {  // a state naming a uniform (ZEnable = gDepthTest) reads its current value
    if (typeof v === "string" && (v in state.values || v in DATA.bindings)) {
      const val = state.values[v] !== undefined ? state.values[v] : (DATA.bindings[v] || {}).value;
      return Array.isArray(val) ? val[0] : val;
    }
    return v;
  }
  const word = (v, nums) => typeof v === "number" && nums ? String(nums[v] || "") : String(v).toLowerCase();
  const truthy = v => !(v === false || v === 0 || /^(false|0)$/i.test(String(v)));
  function applyStates(states, where) {
    const st = {};
    for (const [k, v] of Object.entries(states || {})) st[k.toLowerCase()] = stateValue(v);
    for (const k of Object.keys(st)) {
      if (HANDLED.indexOf(k) < 0) message("note", where + ": render state " + k + " is not applied by the preview");
    }
    const blend = "alphablendenable" in st && truthy(st.alphablendenable);
    if (blend) {
      gl.enable(gl.BLEND);
      const f = (v, dflt) => gl[BLEND[word(v === undefined ? dflt : v, BLEND_NUM)] || BLEND[dflt]];
      const op = (v) => {
        const name = BLENDOP[word(v === undefined ? "add" : v, [null, "add", "subtract", "revsubtract", "min", "max"])];
        return (name === "MIN" || name === "MAX") && api.webgl === 1 ? gl.FUNC_ADD : gl[name || "FUNC_ADD"];
      };
      const sep = "separatealphablendenable" in st && truthy(st.separatealphablendenable);
      gl.blendFuncSeparate(f(st.srcblend, "one"), f(st.destblend, "zero"),
                           sep ? f(st.srcblendalpha, "one") : f(st.srcblend, "one"),
                           sep ? f(st.destblendalpha, "zero") : f(st.destblend, "zero"));
      gl.blendEquationSeparate(op(st.blendop), sep ? op(st.blendopalpha) : op(st.blendop));
    } else {
      gl.disable(gl.BLEND);
    }
    const z = !("zenable" in st) || truthy(st.zenable);
    if (z) gl.enable(gl.DEPTH_TEST); else gl.disable(gl.DEPTH_TEST);
    gl.depthMask(!("zwriteenable" in st) || truthy(st.zwriteenable));
    gl.depthFunc(gl[FUNC[word("zfunc" in st ? st.zfunc : "lessequal", FUNC_NUM)] || "LEQUAL"]);
    const cull = word("cullmode" in st ? st.cullmode : "ccw", [null, "none", "cw", "ccw"]);
    gl.frontFace(gl.CW);  // D3D9's front faces (the reflection's vpos_convention)
    if (cull === "none") gl.disable(gl.CULL_FACE);
    else { gl.enable(gl.CULL_FACE); gl.cullFace(cull === "cw" ? gl.FRONT : gl.BACK); }
    let mask = 15;
    if ("colorwriteenable" in st) {
      const v = st.colorwriteenable;
      if (typeof v === "number") mask = v;
      else {
        mask = 0;
        for (const part of String(v).toLowerCase().split(/[|, ]+/)) {
          mask |= { red: 1, green: 2, blue: 4, alpha: 8 }[part] || 0;
        }
      }
    }
    gl.colorMask(!!(mask & 1), !!(mask & 2), !!(mask & 4), !!(mask & 8));
  }

  // ------------------------------------------------------------------ drawing
  function draw(tech, pass, meshName, scene, boundColor) {
    const p = program(tech, pass);
    if (!p) return;
    gl.useProgram(p.prog);
    const m = mesh(meshName);
    const used = [];
    for (const a of p.refl.attributes) {
      const loc = a.location;
      const src = m.buffers[a.semantic];
      const integer = /^[iu]vec|^u?int/.test(a.type);
      if (!src) {
        gl.disableVertexAttribArray(loc);
        if (integer && gl.vertexAttribI4i) gl.vertexAttribI4i(loc, 0, 0, 0, 0);
        else gl.vertexAttrib4f(loc, 0, 0, 0, 1);
        continue;
      }
      gl.enableVertexAttribArray(loc);
      used.push(loc);
      if (integer && api.webgl === 2) {
        if (!src.ibuf) {
          src.ibuf = gl.createBuffer();
          gl.bindBuffer(gl.ARRAY_BUFFER, src.ibuf);
          gl.bufferData(gl.ARRAY_BUFFER, new Int32Array(Array.from(src.data, Math.round)), gl.STATIC_DRAW);
        }
        gl.bindBuffer(gl.ARRAY_BUFFER, src.ibuf);
        gl.vertexAttribIPointer(loc, src.size, gl.INT, 0, 0);
      } else {
        gl.bindBuffer(gl.ARRAY_BUFFER, src.buf);
        gl.vertexAttribPointer(loc, src.size, gl.FLOAT, false, 0, 0);
      }
    }
    setUniforms(p, scene);
    bindSamplers(p, boundColor);
    applyStates(p.refl.states, "technique " + tech.name + ", pass " + pass.name);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, m.ibo);
    gl.drawElements(gl.TRIANGLES, m.indices.length, gl.UNSIGNED_SHORT, 0);
    for (const loc of used) gl.disableVertexAttribArray(loc);
    api.drawn.push(tech.name + "." + pass.name);
  }

  // the host's scene for `ScriptExternal=color`: a lit, checkered sphere (fxtool's own GLSL ES 1.00)
  let external = null;
  function drawExternal(scene) {
    if (!external) {
      const vs = "attribute vec4 a_POSITION0; attribute vec2 a_TEXCOORD0; attribute vec3 a_NORMAL0;\n" +
        "uniform mat4 object_to_clip; varying vec2 uv; varying vec3 n;\n" +
        "void main() { uv = a_TEXCOORD0; n = a_NORMAL0; gl_Position = object_to_clip * a_POSITION0;\n" +
        "  gl_Position.z = 2.0 * gl_Position.z - gl_Position.w; }";
      const fs = "precision highp float; varying vec2 uv; varying vec3 n; uniform vec3 light_world;\n" +
        "void main() { float c = mod(floor(uv.x * 16.0) + floor(uv.y * 8.0), 2.0);\n" +
        "  float d = 0.2 + 0.8 * max(dot(normalize(n), normalize(light_world)), 0.0);\n" +
        "  gl_FragColor = vec4(mix(vec3(0.9, 0.5, 0.2), vec3(0.2, 0.5, 0.9), c) * d, 1.0); }";
      const p = gl.createProgram();
      gl.attachShader(p, compile(gl.VERTEX_SHADER, vs, "scene vertex"));
      gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fs, "scene fragment"));
      ["a_POSITION0", "a_TEXCOORD0", "a_NORMAL0"].forEach((a, i) => gl.bindAttribLocation(p, i, a));
      gl.linkProgram(p);
      external = p;
    }
    gl.useProgram(external);
    const m = DATA.meshes.sphere && mesh("sphere");
    const sems = ["POSITION0", "TEXCOORD0", "NORMAL0"];
    sems.forEach((s, i) => {
      gl.enableVertexAttribArray(i);
      gl.bindBuffer(gl.ARRAY_BUFFER, m.buffers[s].buf);
      gl.vertexAttribPointer(i, m.buffers[s].size, gl.FLOAT, false, 0, 0);
    });
    const mats = standardMatrices("sphere", scene.width, scene.height, scene.cam);
    gl.uniformMatrix4fv(gl.getUniformLocation(external, "object_to_clip"), false,
                        new Float32Array(flat(mats.WORLDVIEWPROJECTION)));
    gl.uniform3fv(gl.getUniformLocation(external, "light_world"), new Float32Array([-2, 3, 4]));
    applyStates({ CullMode: "None" }, "scene");
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, m.ibo);
    gl.drawElements(gl.TRIANGLES, m.indices.length, gl.UNSIGNED_SHORT, 0);
    sems.forEach((s, i) => gl.disableVertexAttribArray(i));
  }

  // Script-driven render-target chains (DXSAS: RenderColorTarget, RenderDepthStencilTarget, Clear*, Pass, Draw,
  // ScriptExternal, Loop*), from the parsed `script` of the reflection
  function runScript(tech, commands, scene, ctx, pass) {
    for (let i = 0; i < commands.length; i++) {
      const cmd = String(commands[i].command), value = commands[i].value === undefined ? "" :
        String(commands[i].value).trim();
      const c = cmd.toLowerCase();
      if (/^rendercolortarget\d*$/.test(c)) {
        if (!/^rendercolortarget0?$/.test(c)) { message("note", "Script " + cmd + ": only target 0 is drawn"); continue; }
        if (value && !DATA.render_targets[value]) { message("error", "Script " + cmd + "=" + value +
                                                            ": no RENDERCOLORTARGET texture of that name"); continue; }
        ctx.color = value;
        ctx.size = bindTargets(ctx.color, ctx.depth);
      } else if (c === "renderdepthstenciltarget") {
        ctx.depth = value;
        ctx.size = bindTargets(ctx.color, ctx.depth);
      } else if (c === "clearsetcolor") {
        const v = value in state.values ? state.values[value] : bindingOrDefault(value);
        ctx.clearColor = flat(v === undefined || v === null ? [0, 0, 0, 0] : v).concat([0, 0, 0, 0]).slice(0, 4);
      } else if (c === "clearsetdepth") {
        const v = bindingOrDefault(value);
        ctx.clearDepth = v === null || v === undefined ? 1 : flat(v)[0];
      } else if (c === "clearsetstencil") {
        const v = bindingOrDefault(value);
        ctx.clearStencil = v === null || v === undefined ? 0 : flat(v)[0];
      } else if (c === "clear") {
        gl.colorMask(true, true, true, true);
        gl.depthMask(true);
        const what = value.toLowerCase();
        if (what === "color") { gl.clearColor(...ctx.clearColor); gl.clear(gl.COLOR_BUFFER_BIT); }
        else if (what === "depth") { gl.clearDepth(ctx.clearDepth); gl.clear(gl.DEPTH_BUFFER_BIT); }
        else if (what === "stencil") { gl.clearStencil(ctx.clearStencil); gl.clear(gl.STENCIL_BUFFER_BIT); }
      } else if (c === "pass") {
        const p = tech.passes.find(q => q.name === value);
        if (!p) { message("error", "Script Pass=" + value + ": technique " + tech.name + " has no such pass"); continue; }
        if (p.script && p.script.length) runScript(tech, p.script, scene, ctx, p);
        else draw(tech, p, state.mesh, Object.assign({}, scene, sizeOf(ctx)), ctx.color);
      } else if (c === "draw") {
        if (!pass) { message("note", "Script Draw outside a pass: ignored"); continue; }
        const which = value.toLowerCase() === "buffer" ? "quad" : state.mesh;
        draw(tech, pass, which, Object.assign({}, scene, sizeOf(ctx)), ctx.color);
      } else if (c === "scriptexternal") {
        if (value.toLowerCase() === "color" && ctx.color && !ctx.externalDrawn) {
          drawExternal(Object.assign({}, scene, sizeOf(ctx)));
          ctx.externalDrawn = true;
        }
      } else if (c === "loopbycount") {
        const end = findLoopEnd(commands, i);
        const n = Math.max(0, Math.floor(flat(bindingOrDefault(value) || [1])[0]));
        for (let k = 0; k < n; k++) {
          ctx.loopIndex = k;
          runScript(tech, commands.slice(i + 1, end), scene, ctx, pass);
        }
        i = end;
      } else if (c === "loopgetindex") {
        state.values[value] = ctx.loopIndex || 0;
      } else if (c === "technique" || c === "loopend") {
        // technique choice: initialTechnique(); a LoopEnd is consumed by its LoopByCount
      } else {
        message("note", "Script command " + cmd + " is not run by the preview");
      }
    }
  }
  function findLoopEnd(commands, start) {
    let depth = 0;
    for (let j = start + 1; j < commands.length; j++) {
      const c = String(commands[j].command).toLowerCase();
      if (c === "loopbycount") depth++;
      else if (c === "loopend" && depth-- === 0) return j;
    }
    return commands.length;
  }
  function bindingOrDefault(name) {
    if (name in state.values) return state.values[name];
    const b = DATA.bindings[name];
    if (b && "value" in b) return b.value;
    for (const t of DATA.techniques) for (const p of t.passes) {
      const prog = p.programs[TARGET];
      const u = prog && prog.reflection && prog.reflection.uniforms.find(x => x.name === name);
      if (u) return u["default"];
    }
    return null;
  }
  function sizeOf(ctx) { return { width: ctx.size[0], height: ctx.size[1] }; }

  let pending = false;
  function requestDraw() {
    if (!pending) { pending = true; requestAnimationFrame(frame); }
  }
  let animated = false;
  function frame() {
    pending = false;
    if (!gl) return;
    api.drawn = [];
    const tech = DATA.techniques.find(t => t.name === state.technique) || DATA.techniques[0];
    const time = frozenTime !== null ? frozenTime : (performance.now() - state.t0) / 1000;
    const cam = camera();
    const scene = { cam: cam, time: time, width: canvas.width, height: canvas.height,
                    mats: standardMatrices(state.mesh, canvas.width, canvas.height, cam) };
    const ctx = { color: "", depth: "", clearColor: [0, 0, 0, 0], clearDepth: 1, clearStencil: 0,
                  size: bindTargets("", "") };
    gl.colorMask(true, true, true, true);
    gl.depthMask(true);
    gl.clearColor(0, 0, 0, 1);
    gl.clearDepth(1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
    try {
      if (!tech) message("error", DATA.effect + ": the effect has no technique to draw");
      else if (tech.script && tech.script.length && !state.pass) runScript(tech, tech.script, scene, ctx, null);
      else {
        for (const p of tech.passes) {
          if (state.pass && p.name !== state.pass) continue;
          const which = p.script && p.script.some(c => /^draw$/i.test(c.command) && /^buffer$/i.test(c.value)) ?
            "quad" : state.mesh;
          draw(tech, p, which, scene, "");
        }
      }
    } catch (e) {
      message("error", DATA.effect + ": error: the preview failed: " + e.message);
    }
    bindTargets("", "");
    for (let err = gl.getError(), n = 0; err !== gl.NO_ERROR && n < 8; err = gl.getError(), n++) {
      message("error", DATA.effect + ": error: WebGL error 0x" + err.toString(16) + " drawing technique " +
              (tech ? tech.name : "?"));
    }
    api.frames++;
    document.getElementById("status").textContent = "WebGL " + api.webgl + " (" + TARGET + "), " + api.renderer +
      " - drag to orbit, wheel to zoom";
    if (animated && frozenTime === null) requestDraw();
  }

  // ------------------------------------------------------------------ widgets
  function hex(v) {
    return "#" + v.slice(0, 3).map(x => Math.round(Math.min(1, Math.max(0, x)) * 255).toString(16)
      .padStart(2, "0")).join("");
  }
  function setText(v) { return Array.isArray(v) ? flat(v).map(x => +(+x).toPrecision(6)).join(",") : String(v); }
  function updateSets() {
    const parts = [];
    for (const w of DATA.widgets) {
      const v = state.values[w.name];
      if (v === undefined || JSON.stringify(v) === JSON.stringify(w["default"])) continue;
      parts.push("--set " + w.name + "=" + setText(v));
    }
    document.getElementById("sets").value = parts.join(" ");
    sessionStorage.setItem(STORE_KEY, JSON.stringify({ origin: ORIGIN, state: { values: state.values,
      technique: state.technique, pass: state.pass, mesh: state.mesh, yaw: state.yaw, pitch: state.pitch,
      distance: state.distance } }));
  }
  function setValue(name, v) {
    state.values[name] = v;
    updateSets();
    requestDraw();
  }
  function buildWidgets() {
    const box = document.getElementById("widgets");
    for (const w of DATA.widgets) {
      const row = document.createElement("div");
      row.className = "row";
      const label = document.createElement("label");
      label.textContent = w.label + (w.label !== w.name ? " (" + w.name + ")" : "");
      row.appendChild(label);
      const current = () => (w.name in state.values ? state.values[w.name] : w.value);
      const shown = document.createElement("span");
      shown.className = "val";
      const show = () => { shown.textContent = setText(current()); };
      let input;
      if (w.kind === "slider" && w.components === 1) {
        input = document.createElement("input");
        Object.assign(input, { type: "range", min: w.min, max: w.max, step: w.step });
        input.value = current();
        input.oninput = () => { setValue(w.name, parseFloat(input.value)); show(); };
      } else if (w.kind === "color") {
        input = document.createElement("input");
        input.type = "color";
        input.value = hex(flat(current() || [1, 1, 1, 1]));
        input.oninput = () => {
          const c = [1, 3, 5].map(i => parseInt(input.value.substr(i, 2), 16) / 255);
          const old = flat(current() || [1, 1, 1, 1]);
          setValue(w.name, w.components === 4 ? c.concat([old[3] === undefined ? 1 : old[3]]) : c);
          show();
        };
      } else if (w.kind === "checkbox") {
        input = document.createElement("input");
        input.type = "checkbox";
        input.checked = truthy(current());
        input.onchange = () => { setValue(w.name, input.checked); show(); };
      } else if (w.kind === "list") {
        input = document.createElement("select");
        w.items.forEach((item, i) => { const o = document.createElement("option"); o.value = i; o.textContent = item;
                                       input.appendChild(o); });
        input.value = current() || 0;
        input.onchange = () => { setValue(w.name, parseInt(input.value, 10)); show(); };
      } else {
        input = document.createElement("span");
        const v = flat(current() === null || current() === undefined ? new Array(w.components).fill(0) : current());
        v.forEach((x, i) => {
          const box1 = document.createElement("input");
          Object.assign(box1, { type: "number", step: "any", value: x });
          if (w.kind === "slider") Object.assign(box1, { min: w.min, max: w.max, step: w.step });
          box1.oninput = () => {
            const now = flat(current() || v).slice();
            now[i] = parseFloat(box1.value) || 0;
            setValue(w.name, w.components === 1 ? now[0] : now);
            show();
          };
          input.appendChild(box1);
        });
      }
      input.id = "w-" + w.name;
      input.className = "widget";
      row.appendChild(input);
      row.appendChild(shown);
      show();
      box.appendChild(row);
    }
  }
  function buildPickers() {
    const techSel = document.getElementById("technique"), passSel = document.getElementById("pass");
    for (const t of DATA.techniques) {
      const o = document.createElement("option");
      o.value = o.textContent = t.name;
      techSel.appendChild(o);
    }
    const fillPasses = () => {
      passSel.innerHTML = "";
      const t = DATA.techniques.find(x => x.name === state.technique);
      const all = document.createElement("option");
      all.value = "";
      all.textContent = t && t.script && t.script.length ? "all (the technique's Script)" : "all, in order";
      passSel.appendChild(all);
      for (const p of t ? t.passes : []) {
        const o = document.createElement("option");
        o.value = o.textContent = p.name;
        passSel.appendChild(o);
      }
      passSel.value = state.pass;
    };
    techSel.value = state.technique;
    fillPasses();
    techSel.onchange = () => { state.technique = techSel.value; state.pass = ""; fillPasses(); updateSets(); requestDraw(); };
    passSel.onchange = () => { state.pass = passSel.value; updateSets(); requestDraw(); };
    const meshSel = document.getElementById("mesh");
    meshSel.value = state.mesh;
    meshSel.onchange = () => { state.mesh = meshSel.value; updateSets(); requestDraw(); };
    document.getElementById("reset-camera").onclick = () => {
      Object.assign(state, { yaw: Math.atan2(eye0[0], eye0[2]), pitch: Math.asin(eye0[1] / dist0), distance: dist0 });
      updateSets();
      requestDraw();
    };
    document.getElementById("copy-sets").onclick = () => {
      const area = document.getElementById("sets");
      area.select();
      if (navigator.clipboard) navigator.clipboard.writeText(area.value).catch(() => document.execCommand("copy"));
      else document.execCommand("copy");
    };
  }
  function orbitControls() {
    let drag = null;
    canvas.addEventListener("mousedown", e => { drag = [e.clientX, e.clientY]; });
    window.addEventListener("mouseup", () => { drag = null; });
    window.addEventListener("mousemove", e => {
      if (!drag) return;
      state.yaw -= (e.clientX - drag[0]) * 0.01;
      state.pitch = Math.max(-1.55, Math.min(1.55, state.pitch + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      updateSets();
      requestDraw();
    });
    canvas.addEventListener("wheel", e => {
      e.preventDefault();
      state.distance = Math.max(1.05, Math.min(50, state.distance * Math.exp(e.deltaY * 0.001)));
      updateSets();
      requestDraw();
    }, { passive: false });
  }
  function watchForChanges() {  // --serve: reload when the effect or an include changes, keeping the values
    let seen = null;
    const poll = () => {
      fetch(CONFIG.reload_url, { cache: "no-store" }).then(r => r.text()).then(token => {
        if (seen !== null && token !== seen) { updateSets(); location.reload(); return; }
        seen = token;
        setTimeout(poll, 500);
      }).catch(() => setTimeout(poll, 2000));
    };
    poll();
  }

  // ------------------------------------------------------------------ test and tool hooks
  api.readPixels = () => {  // RGBA8, row 0 = the top (as fxtool render writes images), base64
    frame();
    const w = canvas.width, h = canvas.height, px = new Uint8Array(w * h * 4), out = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    for (let y = 0; y < h; y++) out.set(px.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    let s = "";
    for (let i = 0; i < out.length; i += 0x8000) s += String.fromCharCode.apply(null, out.subarray(i, i + 0x8000));
    return btoa(s);
  };
  api.setValue = (name, v) => { setValue(name, v); frame(); };
  api.select = (technique, pass) => { state.technique = technique; state.pass = pass || ""; frame(); };
  api.uniform = (technique, pass, name) => {  // the value the GL program holds now
    const p = programs[technique + "\u0000" + pass];
    const u = p && p.refl.uniforms.find(x => x.name === name);
    const info = u && p.uniforms[u.glsl_name];
    if (!info) return null;
    const v = gl.getUniform(p.prog, info.loc);
    return v && v.length !== undefined ? Array.from(v) : v;
  };
  api.frame = frame;

  if (!gl) {
    message("error", DATA.effect + ": error: this browser gives no WebGL context: the effect cannot be drawn");
  } else {
    canvas.addEventListener("webglcontextlost", () => message("error", DATA.effect + ": error: WebGL context lost"));
    for (const n of DATA.notes) message("note", n);
    animated = Object.values(DATA.bindings).some(b => b.time);
    buildPickers();
    buildWidgets();
    orbitControls();
    updateSets();
    frame();
    if (CONFIG.reload_url) watchForChanges();
  }
  api.ready = true;
})();
