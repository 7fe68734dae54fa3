// fxtool preview, part 3 of 4: drawing a pass, the ScriptExternal scene, Script chains, a frame.
// Hand-written for fxtool (MIT, as fxtool); the four parts run as one function's body (page.py wraps them).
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
      else if (tech.script && tech.script.some(c => /^pass$/i.test(c.command)) && !state.pass) {
        runScript(tech, tech.script, scene, ctx, null);
      } else {
        if (tech.script && tech.script.length && !state.pass && tech.passes.length) {
          message("note", "technique " + tech.name + ": its Script names no Pass; its passes are drawn in order");
        }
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

