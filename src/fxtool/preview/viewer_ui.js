// fxtool preview, part 4 of 4: widgets, pickers, orbit controls, --serve's reload, test hooks, start.
// Hand-written for fxtool (MIT, as fxtool); the four parts run as one function's body (page.py wraps them).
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
