/* chassisfe report player: the page's figures, the animated mode shapes and the manoeuvre
   playback, built in the browser from the page's compact data (report/page.py).

   Everything is drawn after the page has painted: plotly.js and this script come last in the
   body, and start() draws the plots near the view one by one, nearest first, yielding to the
   browser between them, and the others as the reader scrolls to them (start, below).

   The 3D viewers step through their states themselves (no plotly animation frames): a mode's
   shape at a phase (degrees) and the car at a time are computed from one shape per mode and
   from the recorded motion when shown; an HTML range input linear in phase or time, Play and
   Pause. */
window.chassisfe = (function () {
  "use strict";
  const CONFIG = {displaylogo: false, responsive: true};

  function decode(b64, type) {
    const bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return type === "i2" ? new Int16Array(bytes.buffer) :
      type === "i1" ? new Int8Array(bytes.buffer) : new Float32Array(bytes.buffer);
  }

  function readData(id) {
    return JSON.parse(document.getElementById(id).textContent);
  }

  /* coordinates of a polyline index list (-1: a gap) over points P (flat xyz) */
  function polyline(P, idx) {
    const x = [], y = [], z = [];
    for (const i of idx) {
      if (i < 0) { x.push(null); y.push(null); z.push(null); continue; }
      x.push(P[3 * i]); y.push(P[3 * i + 1]); z.push(P[3 * i + 2]);
    }
    return {x: x, y: y, z: z};
  }

  function pairs(P, flat) {               /* segments [a0, b0, a1, b1, ...] with gaps */
    const idx = [];
    for (let k = 0; k < flat.length; k += 2) idx.push(flat[k], flat[k + 1], -1);
    return polyline(P, idx);
  }

  function bounds(lo, hi, P) {
    for (let i = 0; i + 2 < P.length; i += 3)
      for (let a = 0; a < 3; a++) {
        const v = P[i + a];
        if (v === null || !isFinite(v)) continue;
        lo[a] = Math.min(lo[a], v); hi[a] = Math.max(hi[a], v);
      }
  }

  /* a scene that holds lo..hi to scale, axis titles in ISO axes */
  function box(lo, hi) {
    const span = [0, 1, 2].map(a => hi[a] - lo[a]), m = Math.max(...span);
    const title = ["x forward (m)", "y left (m)", "z up (m)"];
    const scene = {aspectmode: "manual",
      aspectratio: {x: span[0] / m, y: span[1] / m, z: span[2] / m}};
    ["xaxis", "yaxis", "zaxis"].forEach((k, a) => {
      scene[k] = {range: [lo[a], hi[a]], autorange: false, title: {text: title[a]},
                  nticks: 4};
    });
    return scene;
  }

  /* round tick values over [a, b] */
  function niceTicks(a, b, most) {
    const span = b - a;
    if (!(span > 0)) return [a];
    const raw = span / most, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 2.5, 5, 10].map(f => f * mag).find(s => s >= raw) || 10 * mag;
    const out = [];
    for (let v = Math.ceil(a / step - 1e-9) * step; v <= b + 1e-9 * span; v += step) out.push(v);
    return out;
  }

  /* The controls of a 3D viewer, in HTML under the plot: Play, Pause, the value shown, and a
     range input linear in the value (time or phase) with its ticks. onValue(v) draws. */
  function stepper(holder, opts) {
    holder.innerHTML = "";
    holder.className = "player";
    const play = document.createElement("button"), pause = document.createElement("button");
    play.textContent = "Play"; pause.textContent = "Pause";
    play.className = "play"; pause.className = "pause";
    const label = document.createElement("span");
    label.className = "now";
    const range = document.createElement("input");
    range.type = "range";
    const ticks = document.createElement("div");
    ticks.className = "ticks";
    const row = document.createElement("div");
    row.className = "buttons";
    row.append(play, pause, label);
    const track = document.createElement("div");
    track.className = "track";
    track.append(range, ticks);
    holder.append(row, track);
    const state = {playing: false, timer: null, values: [], index: 0};

    function setValues(values, digits, unit, prefix) {
      state.values = values; state.digits = digits; state.unit = unit; state.prefix = prefix;
      const a = values[0], b = values[values.length - 1];
      range.min = a; range.max = b;
      range.step = "any";
      ticks.innerHTML = "";
      const marks = opts.ticks ? opts.ticks(a, b) : niceTicks(a, b, 6);
      const gap = marks.length > 1 ? marks[1] - marks[0] : 1;
      const tickDigits = opts.tickDigits !== undefined ? opts.tickDigits :
        Math.max(0, Math.min(6, Math.ceil(-Math.log10(gap) + 1e-9)));
      for (const v of marks) {
        const t = document.createElement("span");
        t.textContent = Number(v.toFixed(6)).toFixed(tickDigits) + (opts.tickUnit || "");
        t.style.left = (b > a ? 100 * (v - a) / (b - a) : 0) + "%";
        ticks.appendChild(t);
      }
    }
    function nearest(v) {
      const vals = state.values;
      let lo = 0, hi = vals.length - 1;
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (vals[m] < v) lo = m; else hi = m; }
      return Math.abs(vals[lo] - v) <= Math.abs(vals[hi] - v) ? lo : hi;
    }
    function show(i, fromInput, labelOnly) {
      state.index = i;
      const v = state.values[i];
      if (!fromInput) range.value = v;
      label.textContent = state.prefix + v.toFixed(state.digits) + state.unit;
      return labelOnly ? null : opts.onValue(i, v);
    }
    function stop() {
      state.playing = false;
      if (state.timer) clearTimeout(state.timer);
      state.timer = null;
    }
    function tick() {
      if (!state.playing) return;
      const started = performance.now();
      const next = (state.index + 1) % state.values.length;
      Promise.resolve(show(next, false)).then(() => {
        if (!state.playing) return;
        const wait = Math.max(0, opts.interval - (performance.now() - started));
        state.timer = setTimeout(tick, wait);
      });
    }
    play.addEventListener("click", () => { if (!state.playing) { state.playing = true; tick(); } });
    pause.addEventListener("click", stop);
    range.addEventListener("input", () => { stop(); show(nearest(Number(range.value)), true); });
    return {setValues: setValues, show: show, stop: stop, state: state, range: range};
  }

  /* ---- plain figures (report/page.py figure()) ----------------------------------------- */
  function drawFigure(div) {
    const spec = readData(div.id + "-fig");
    return Plotly.newPlot(div, spec.data, spec.layout, Object.assign({}, CONFIG, spec.config));
  }

  /* ---- mode shapes ---------------------------------------------------------------- */
  const PHASE_STEP = 15;                          /* degrees between the shapes drawn */

  function modeViewer(div) {
    const sets = readData(div.id + "-data");
    const select = document.getElementById(div.id + "-select");
    const info = document.getElementById(div.id + "-info");
    const controls = stepper(document.getElementById(div.id + "-player"), {
      interval: 60, tickDigits: 0, tickUnit: "\u00b0",
      ticks: () => [0, 90, 180, 270, 360],
      onValue: (i, phase) => draw(phase)});
    const phases = [];
    for (let p = 0; p <= 360; p += PHASE_STEP) phases.push(p);
    controls.setValues(phases, 0, "\u00b0", "phase ");
    sets.forEach(s => { s.X = decode(s.xyz, "f4"); });
    let current = null;
    function shape(phase) {
      const {set, q} = current, X = set.X;
      const s = Math.cos(Math.PI * phase / 180) * set.amplitude / 127;
      const P = new Float32Array(X.length);
      for (let i = 0; i < X.length; i++) P[i] = X[i] + s * q[i];
      return P;
    }
    function traces(P) {
      const set = current.set, out = [polyline(P, set.chassis), polyline(P, set.parts)];
      if (set.tri) {
        const n = P.length / 3, x = new Array(n), y = new Array(n), z = new Array(n);
        for (let i = 0; i < n; i++) { x[i] = P[3 * i]; y[i] = P[3 * i + 1]; z[i] = P[3 * i + 2]; }
        out.push({x: x, y: y, z: z});
      } else out.push({x: [], y: [], z: []});
      return out;
    }
    function draw(phase) {
      if (!current) return null;
      div._cfPhase = phase;
      div._cfCurrent = controls.state.index;
      const t = traces(shape(phase));
      return Plotly.restyle(div, {x: t.map(d => d.x), y: t.map(d => d.y), z: t.map(d => d.z)},
                            [0, 1, 2]);
    }
    function show(value) {
      controls.stop();
      const [si, mi] = value.split(":").map(Number), set = sets[si], mode = set.modes[mi];
      current = {set: set, mode: mode, q: decode(mode.u, "i1")};
      const X = set.X, t = traces(shape(0));
      const data = [
        Object.assign({type: "scatter3d", mode: "lines", name: "chassis",
          line: {color: "#1f4e9c", width: 3}}, t[0]),
        Object.assign({type: "scatter3d", mode: "lines", name: "suspension",
          line: {color: "#e07b00", width: 3}, showlegend: set.parts.length > 0}, t[1]),
        Object.assign({type: "mesh3d", i: set.tri ? set.tri[0] : [], j: set.tri ? set.tri[1] : [],
          k: set.tri ? set.tri[2] : [], color: "#8fb8de", opacity: 0.55, name: "panels",
          showlegend: !!set.tri, flatshading: true}, t[2]),
        Object.assign({type: "scatter3d", mode: "lines", name: "undeformed",
          line: {color: "#bbbbbb", width: 1}}, polyline(X, set.chassis.concat([-1], set.parts)))];
      const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      bounds(lo, hi, X);
      const pad = set.amplitude * 1.1;
      const title = set.title + ": mode " + mode.n + ", " + mode.kind +
        (mode.f !== undefined ? ", " + mode.f.toFixed(2) + " Hz" : "");
      const layout = {title: {text: title, x: 0.01, xanchor: "left", y: 0.985, yanchor: "top",
                              font: {size: 14}},
        margin: {l: 0, r: 0, t: 34, b: 0}, scene: box(lo.map(v => v - pad), hi.map(v => v + pad)),
        showlegend: true, modebar: {orientation: "v"},
        legend: {orientation: "h", x: 0.01, y: 0.94, yanchor: "top",
                 bgcolor: "rgba(255,255,255,0.7)"}};
      layout.scene.camera = div._fullLayout && div._fullLayout.scene ?
        div._fullLayout.scene.camera : {eye: {x: -0.45, y: -1.0, z: 0.4},
                                        center: {x: 0, y: 0, z: -0.1}};
      info.textContent = "Shares of its motion: " +
        (mode.shares || []).map(s => s[0] + " " + (100 * s[1]).toFixed(0) + " %").join(", ") +
        (mode.why ? ". Named " + mode.kind + " by one rule on these shares: " + mode.why + "." : "");
      div._cfPhase = 0;
      div._cfCurrent = 0;
      return Plotly.react(div, data, layout, CONFIG).then(() => controls.show(0, false, true));
    }
    select.addEventListener("change", () => show(select.value));
    div._cfControls = controls;
    return show(select.value);
  }

  /* ---- manoeuvre playback ---------------------------------------------------------- */
  function playback(div) {
    const d = readData(div.id + "-data");
    const hist = document.getElementById(div.dataset.hist);
    const nr = d.n_rec, nf = d.n_frame, nc = d.corners.length;
    const rigid = decode(d.rigid), elastic = decode(d.elastic);
    /* the frame: nodes X0, per frame shown the rotation R (row-major) and translation T, one
       shape per mode (int16, mode-major, xyz per node) and the modal coordinates q (each
       times its shape's int16 scale) */
    const X0 = decode(d.frame_xyz), Rot = decode(d.R), Tr = decode(d.T), nm = d.n_modes;
    const shapes = nm ? decode(d.shapes, "i2") : null, q = nm ? decode(d.q) : null;
    const ground = decode(d.ground), wheel = decode(d.wheel), heading = decode(d.heading);
    const shift = decode(d.shift), paths = decode(d.paths);
    let scale = d.scale, view = d.views[0], idx = view.idx;
    const now = document.getElementById(div.id + "-scale-now");
    const controls = stepper(document.getElementById(div.id + "-player"), {
      interval: 40, onValue: (k, t) => draw(idx[k])});

    function frameData(i) {
      const sx = shift[3 * i], sy = shift[3 * i + 1], sz = shift[3 * i + 2];
      const F = new Float32Array(3 * nf), P = new Float32Array(3 * nr);
      /* the frame's nodes in the chassis frame: undeformed plus the factor times sum q_m phi_m */
      const L = Float32Array.from(X0);
      for (let m = 0; m < nm; m++) {
        const c = scale * q[i * nm + m], o = 3 * nf * m;
        if (c !== 0) for (let j = 0; j < 3 * nf; j++) L[j] += c * shapes[o + j];
      }
      const r = 9 * i, t3 = 3 * i;
      for (let n = 0; n < nf; n++) {
        const x = L[3 * n], y = L[3 * n + 1], z = L[3 * n + 2];
        F[3 * n] = Rot[r] * x + Rot[r + 1] * y + Rot[r + 2] * z + Tr[t3] - sx;
        F[3 * n + 1] = Rot[r + 3] * x + Rot[r + 4] * y + Rot[r + 5] * z + Tr[t3 + 1] - sy;
        F[3 * n + 2] = Rot[r + 6] * x + Rot[r + 7] * y + Rot[r + 8] * z + Tr[t3 + 2] - sz;
      }
      const s3 = [sx, sy, sz];
      for (let n = 0; n < nr; n++) for (let a = 0; a < 3; a++) {
        const o = 3 * (i * nr + n) + a;
        P[3 * n + a] = rigid[o] + scale * elastic[o] - s3[a];
      }
      /* wheels: circles in the plane of the chassis heading and z, at the ground nodes */
      const wx = [], wy = [], wz = [], gx = [], gy = [], gz = [];
      const hx = heading[3 * i], hy = heading[3 * i + 1];
      const hn = Math.hypot(hx, hy) || 1;
      for (let c = 0; c < nc; c++) {
        const o = 3 * (i * nc + c), r = d.radius[c];
        const cx = wheel[o] - sx, cy = wheel[o + 1] - sy, cz = wheel[o + 2] - sz;
        for (let k = 0; k <= 24; k++) {
          const a = 2 * Math.PI * k / 24;
          wx.push(cx + r * Math.cos(a) * hx / hn); wy.push(cy + r * Math.cos(a) * hy / hn);
          wz.push(cz + r * Math.sin(a));
        }
        wx.push(null); wy.push(null); wz.push(null);
        gx.push(ground[o] - sx); gy.push(ground[o + 1] - sy); gz.push(ground[o + 2] - sz);
      }
      const px = [], py = [], pz = [];
      for (let c = 0; c < nc; c++) {
        for (let k = 0; k < d.n_paths; k++) {
          const o = 3 * (k * nc + c);
          px.push(paths[o] - sx); py.push(paths[o + 1] - sy); pz.push(paths[o + 2] - sz);
        }
        px.push(null); py.push(null); pz.push(null);
      }
      const data = [pairs(F, d.frame_lines), pairs(P, d.skeleton), {x: wx, y: wy, z: wz},
                    {x: gx, y: gy, z: gz}, {x: px, y: py, z: pz}];
      if (d.bump) {
        const bx = [], by = [], bz = [];
        d.bump.x.forEach((x, k) => {
          for (const y of d.bump.y) { bx.push(x - sx); by.push(y - sy); bz.push(d.bump.z[k] - sz); }
        });
        data.push({x: bx, y: by, z: bz});
      }
      return data;
    }

    /* a box about the car over the view's times (the view follows the car): it fills the
       plot; a turn's box is square in plan so that the car fits at any heading */
    function sceneFor(v) {
      const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      const step = Math.max(1, Math.floor(v.idx.length / 24));
      for (let k = 0; k < v.idx.length; k += step) {
        const f = frameData(v.idx[k]);
        [f[0], f[2], f[3]].forEach(tr => bounds(lo, hi,
          tr.x.flatMap((x, j) => [x, tr.y[j], tr.z[j]])));
      }
      if (d.yawing) {
        const cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
        const half = Math.max(hi[0] - lo[0], hi[1] - lo[1]) / 2;
        lo[0] = cx - half; hi[0] = cx + half; lo[1] = cy - half; hi[1] = cy + half;
      }
      const pad = 0.08;
      const scene = box([lo[0] - pad, lo[1] - pad, lo[2] - 0.03], [hi[0] + pad, hi[1] + pad, hi[2] + 0.05]);
      /* a turn's square box is larger than the car: the camera further out */
    scene.camera = d.yawing ? {eye: {x: -0.6, y: -1.3, z: 0.55}, center: {x: 0, y: 0, z: -0.06}}
                            : {eye: {x: -0.45, y: -1.0, z: 0.4}, center: {x: 0, y: 0, z: -0.12}};
      return scene;
    }

    function draw(i) {
      div._cfCurrent = i;
      div._cfTime = d.t[i];
      const f = frameData(i);
      mark(d.t[i]);
      return Plotly.restyle(div, {x: f.map(t => t.x), y: f.map(t => t.y), z: f.map(t => t.z)},
                            f.map((_, k) => k));
    }

    function mark(t) {
      if (!hist || !hist.layout) return;
      const upd = {};
      (hist.layout.shapes || []).forEach((_, k) => { upd["shapes[" + k + "].x0"] = t; upd["shapes[" + k + "].x1"] = t; });
      Plotly.relayout(hist, upd);
    }

    function setView(v, initial) {
      controls.stop();
      view = v; idx = v.idx;
      const times = idx.map(i => d.t[i]);
      const digits = times[times.length - 1] - times[0] < 2 ? 3 : 2;
      controls.setValues(times, digits, " s", "t = ");
      document.querySelectorAll("#" + div.id + "-views button").forEach(b => {
        b.classList.toggle("active", b.dataset.view === v.name);
      });
      if (initial) {                  /* drawn as it is: the page set the plots' window */
        div._cfCurrent = idx[0]; div._cfTime = d.t[idx[0]];
        return controls.show(0, false, true);
      }
      if (hist && hist.layout) {
        const upd = {};
        Object.keys(hist.layout).filter(k => /^xaxis\d*$/.test(k)).forEach(k => {
          upd[k + ".range"] = [v.t0, v.t1]; upd[k + ".autorange"] = false;
        });
        Plotly.relayout(hist, upd);
      }
      return Plotly.relayout(div, {scene: sceneFor(v)}).then(() => controls.show(0, false));
    }

    const first = frameData(idx[0]);
    const styled = [
      Object.assign({type: "scatter3d", mode: "lines",
        name: nm ? "frame (elastic x factor)" : "frame (rigid motion)",
        line: {color: "#5b6b7d", width: 3}}, first[0]),
      Object.assign({type: "scatter3d", mode: "lines+markers",
        name: "bulkheads and pickups (elastic x factor)",
        line: {color: "#b42318", width: 5}, marker: {size: 3, color: "#b42318"}}, first[1]),
      Object.assign({type: "scatter3d", mode: "lines", name: "wheels",
        line: {color: "#222", width: 4}}, first[2]),
      Object.assign({type: "scatter3d", mode: "markers", name: "ground nodes",
        marker: {size: 4, color: "#000"}}, first[3]),
      Object.assign({type: "scatter3d", mode: "lines", name: "ground-node paths",
        line: {color: "#2ca02c", width: 2}}, first[4])];
    if (d.bump) {
      const n = d.bump.x.length, I = [], J = [], K = [];
      for (let k = 0; k + 1 < n; k++) { I.push(2 * k, 2 * k + 1); J.push(2 * k + 1, 2 * k + 3); K.push(2 * k + 2, 2 * k + 2); }
      styled.push(Object.assign({type: "mesh3d", i: I, j: J, k: K, color: "#8c564b",
        opacity: 0.9, name: "bump", showlegend: true}, first[5]));
    }
    const layout = {margin: {l: 0, r: 0, t: 4, b: 0}, scene: sceneFor(view),
      modebar: {orientation: "v"},
      legend: {orientation: "h", x: 0.01, y: 0.99, yanchor: "top",
               bgcolor: "rgba(255,255,255,0.7)", font: {size: 11}}};

    const buttons = document.querySelectorAll("#" + div.id + "-scales button");
    function setScale(s) {
      scale = s;
      buttons.forEach(b => b.classList.toggle("active", Number(b.dataset.scale) === s));
      if (now) now.textContent = "(now " + s + "x)";
      return draw(idx[controls.state.index]);
    }
    div._cfControls = controls;
    div._cfSetView = name => setView(d.views.find(v => v.name === name));
    return Plotly.newPlot(div, styled, layout, CONFIG).then(() => {
      buttons.forEach(b => b.addEventListener("click", () => setScale(Number(b.dataset.scale))));
      document.querySelectorAll("#" + div.id + "-views button").forEach(b =>
        b.addEventListener("click", () => setView(d.views.find(v => v.name === b.dataset.view))));
      buttons.forEach(b => b.classList.toggle("active", Number(b.dataset.scale) === scale));
      if (now) now.textContent = "(now " + scale + "x)";
      return setView(view, true);
    });
  }

  const DRAW = {figure: drawFigure, modes: modeViewer, playback: playback};

  /* Draw the plots in view and every 2D figure at once, one at a time, and the 3D views when
     the reader scrolls to within half a screen of them (or drawAll()): the page is
     interactive as soon as what can be seen is drawn, and no hidden 3D view holds the main
     thread meanwhile. Marks: "chassisfe-first-screen" (= "chassisfe-interactive"): the plots
     near the view drawn; "chassisfe-all-drawn" and window.chassisfe.ready: every plot. */
  function start() {
    performance.mark("chassisfe-start");
    const api = window.chassisfe;
    const items = Array.from(document.querySelectorAll("[data-kind]"));
    const screen = window.innerHeight;
    const distance = e => {
      const r = e.getBoundingClientRect();
      return r.bottom < 0 ? -r.bottom : Math.max(0, r.top - screen);
    };
    const queued = new Set();
    let chain = Promise.resolve(), drawn = 0;
    api.ready = items.length === 0;
    function drawOne(e) {
      let done;
      try { done = Promise.resolve(DRAW[e.dataset.kind](e)); }
      catch (err) { console.error(err); done = Promise.resolve(); }
      /* marked once the browser has painted a frame with it (a 3D view's WebGL draws in
         an animation frame after plotly's promise) and let in between the plots */
      return done.catch(err => console.error(err))
        .then(() => new Promise(r => requestAnimationFrame(() => setTimeout(r, 0))))
        .then(() => {
          performance.mark("chassisfe-drawn " + e.id);
          if (++drawn === items.length) {
            performance.mark("chassisfe-all-drawn");
            api.ready = true;
          }
        });
    }
    function enqueue(list) {
      list.filter(e => !queued.has(e)).forEach(e => {
        queued.add(e);
        chain = chain.then(() => drawOne(e));
      });
      return chain;
    }
    /* 2D figures are cheap: all of them now, those in view first; a 3D view (WebGL) when near */
    const gl = e => e.dataset.kind !== "figure" || e.dataset.gl === "1";
    const near = items.filter(e => distance(e) === 0)
      .concat(items.filter(e => distance(e) > 0 && !gl(e)));
    enqueue(near).then(() => {
      performance.mark("chassisfe-first-screen");
      performance.mark("chassisfe-interactive");
    });
    const rest = items.filter(e => !queued.has(e));
    if (rest.length && "IntersectionObserver" in window) {
      const seen = new IntersectionObserver(entries => {
        const now = entries.filter(en => en.isIntersecting).map(en => en.target);
        now.forEach(e => seen.unobserve(e));
        enqueue(now);
      }, {rootMargin: "50% 0px 50% 0px"});
      rest.forEach(e => seen.observe(e));
    } else enqueue(rest);
    api.drawAll = () => enqueue(items);
  }
  return {start: start, decode: decode, ready: false, drawAll: () => Promise.resolve()};
})();
