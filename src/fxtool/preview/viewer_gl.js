// fxtool preview, part 2 of 4: meshes, programs, uniform values, textures, render targets, render states.
// Hand-written for fxtool (MIT, as fxtool); the four parts run as one function's body (page.py wraps them).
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

