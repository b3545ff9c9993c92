// The page of `deconflict view` (apps/cmd_view.cpp embeds it with the data).
// It animates each plan's envelope boxes along their trajectories with
// three.js and plots what the command computed: the exact detector's
// conflicts, margins over time, speeds, altitudes and costs. Positions are
// interpolated here between trajectory points, for drawing only.
//
// Drawing stays cheap for 1,000 UAVs: all boxes of a plan are one mesh (and
// one set of edges over the same corners) whose corners are moved each frame
// and whose colours are sent when they change, all paths of a plan one line
// set (decimated), so a frame is a handful of draw calls whatever the number
// of UAVs.
//
// window.viewer is the page's interface for tests and benchmarks: time(),
// seek(t), play(), pause(), frameSignature() (a hash of the drawn pixels) and
// measureFps(seconds).
(function () {
  "use strict";

  const marks = { script: performance.now() };
  const data = JSON.parse(document.getElementById("data").textContent);
  const scenario = data.scenario;
  const uavs = scenario.uavs;
  const plans = data.plans;
  const n = uavs.length;
  const inFlightOnly = scenario.presence === "in_flight";
  const RED = [0.86, 0.08, 0.08];
  const MAX_PATH_VERTICES = 200000;

  // ------------------------------------------------------------ data --

  // A trajectory as typed arrays, with position lookup by binary search.
  function Track(flat) {
    const k = flat.length / 4;
    this.t = new Float64Array(k);
    this.p = new Float64Array(3 * k);
    for (let j = 0; j < k; ++j) {
      this.t[j] = flat[4 * j];
      this.p[3 * j] = flat[4 * j + 1];
      this.p[3 * j + 1] = flat[4 * j + 2];
      this.p[3 * j + 2] = flat[4 * j + 3];
    }
    this.start = this.t[0];
    this.end = this.t[k - 1];
  }
  // Position at time t into out (hovering at either end); false when the
  // UAV is absent then (presence in_flight).
  Track.prototype.at = function (time, out) {
    const t = this.t, p = this.p, k = t.length;
    if (inFlightOnly && (time < this.start || time > this.end)) return false;
    let j;
    if (time <= t[0]) j = -1;
    else if (time >= t[k - 1]) j = k - 1;
    else {
      let lo = 0, hi = k - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (t[mid] <= time) lo = mid; else hi = mid;
      }
      const s = (time - t[lo]) / (t[hi] - t[lo]);
      for (let a = 0; a < 3; ++a) out[a] = p[3 * lo + a] + s * (p[3 * hi + a] - p[3 * lo + a]);
      return true;
    }
    const at = j < 0 ? 0 : j;
    out[0] = p[3 * at]; out[1] = p[3 * at + 1]; out[2] = p[3 * at + 2];
    return true;
  };

  plans.forEach(function (plan) {
    plan.tracks = plan.trajectories.map(function (f) { return new Track(f); });
    plan.conflictsOf = uavs.map(function () { return []; });
    plan.conflicts.forEach(function (c, k) {
      plan.conflictsOf[c[0]].push(k);
      plan.conflictsOf[c[1]].push(k);
    });
  });
  let t0 = Infinity, t1 = -Infinity;
  plans.forEach(function (plan) {
    plan.tracks.forEach(function (tr) { t0 = Math.min(t0, tr.start); t1 = Math.max(t1, tr.end); });
  });
  if (!(t1 > t0)) t1 = t0 + 1;

  // Distinct colours by the golden angle in hue; clear of the conflict red.
  function uavColour(i) {
    const c = new THREE.Color();
    c.setHSL((0.08 + i * 0.618034) % 1 * 0.8 + 0.1, 0.65, 0.48);
    return c;
  }
  const colours = uavs.map(function (u, i) { return uavColour(i); });
  const cssColour = function (i) { return "#" + colours[i].getHexString(); };

  function fmt(x, digits) { return x === null || x === undefined ? "–" : Number(x).toFixed(digits === undefined ? 3 : digits); }

  // ------------------------------------------------------------ scene --

  const views = document.getElementById("views");
  const renderer = new THREE.WebGLRenderer({ antialias: n <= 200 });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(0xffffff, 1);
  renderer.autoClear = false;
  views.appendChild(renderer.domElement);
  const gl = renderer.getContext();

  const wsMin = new THREE.Vector3().fromArray(scenario.workspace[0]);
  const wsMax = new THREE.Vector3().fromArray(scenario.workspace[1]);
  const centre = wsMin.clone().add(wsMax).multiplyScalar(0.5);
  const diagonal = wsMax.clone().sub(wsMin).length() || 1;
  const camera = new THREE.PerspectiveCamera(40, 1, diagonal / 1000, diagonal * 20);
  camera.up.set(0, 0, 1);
  camera.position.copy(centre).add(new THREE.Vector3(-0.55, -1.05, 0.75).multiplyScalar(diagonal * 1.05));
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  let dirty = true;
  controls.addEventListener("change", function () { dirty = true; });

  // Boxes are drawn from plain (not instanced) geometry whose corners are
  // moved on the CPU: ANGLE on SwiftShader, what headless Chromium has, draws
  // instanced meshes about three times slower than the same vertices merged.
  // Eight corners a box, shared by its faces and its edges, keep what is sent
  // each frame small; faces are shaded flat from screen-space derivatives.
  const boxVertex = [
    "attribute vec4 tint;", "uniform float fade;", "varying vec3 vColour;", "varying vec3 vView;",
    "varying float vShown;",
    "void main() {",
    "  vColour = mix(tint.rgb, vec3(1.0), fade);",
    "  vShown = tint.w;",
    "  vec4 view = modelViewMatrix * vec4(position, 1.0);",
    "  vView = view.xyz;",
    "  gl_Position = tint.w < 0.5 ? vec4(2.0, 2.0, 2.0, 1.0) : projectionMatrix * view;",
    "}"].join("\n");
  const boxFragment = [
    "uniform float opacity;", "uniform float shade;", "varying vec3 vColour;", "varying vec3 vView;",
    "varying float vShown;",
    "void main() {",
    "  if (vShown < 0.5) discard;",
    "  float light = 0.45;",
    "  if (shade > 0.5) {",
    "    vec3 n = normalize(cross(dFdx(vView), dFdy(vView)));",
    "    light = 0.55 + 0.45 * abs(dot(n, normalize(vec3(0.3, 0.5, 1.0))));",
    "  }",
    "  gl_FragColor = vec4(vColour * light, opacity);",
    "}"].join("\n");

  function boxMaterial(faces, overlaid) {
    return new THREE.ShaderMaterial({
      uniforms: { shade: { value: faces ? 1 : 0 }, fade: { value: overlaid ? 0.45 : 0 },
                  opacity: { value: overlaid ? 0.55 : 1 } },
      vertexShader: boxVertex, fragmentShader: boxFragment, extensions: { derivatives: true },
      transparent: overlaid, depthWrite: !overlaid,
    });
  }

  // Corner c of a box is (±, ±, ±) by its bits; its 12 triangles and 12 edges.
  const CORNER_TRIANGLES = [0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2,
                            1, 3, 7, 1, 7, 5];
  const CORNER_EDGES = [0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7];

  // All envelope boxes of one plan: one set of corners (relative to their
  // UAV in `local`, placed each frame), drawn as faces and as edges.
  function PlanBoxes(plan) {
    const owners = [], boxes = [];
    uavs.forEach(function (u, i) { u.boxes.forEach(function (b) { owners.push(i); boxes.push(b); }); });
    const count = boxes.length;
    this.owner = Int32Array.from(owners);
    this.count = count;
    this.local = new Float32Array(24 * count);
    boxes.forEach(function (b, k) {
      for (let c = 0; c < 8; ++c)
        for (let a = 0; a < 3; ++a) this.local[24 * k + 3 * c + a] = b[a] + ((c >> a) & 1 ? b[3 + a] : -b[3 + a]);
    }, this);
    this.position = new THREE.BufferAttribute(new Float32Array(this.local), 3);
    this.tint = new THREE.BufferAttribute(new Float32Array(32 * count), 4);
    this.position.setUsage(THREE.DynamicDrawUsage);
    this.tint.setUsage(THREE.DynamicDrawUsage);
    this.state = new Int8Array(count).fill(-1);  // the tint each box has: -1 none yet
    const self = this;
    function geometry(pattern) {
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", self.position);
      g.setAttribute("tint", self.tint);
      const index = new Uint32Array(pattern.length * count);
      for (let k = 0; k < count; ++k) for (let j = 0; j < pattern.length; ++j) index[k * pattern.length + j] = pattern[j] + 8 * k;
      g.setIndex(new THREE.BufferAttribute(index, 1));
      return g;
    }
    this.faces = new THREE.Mesh(geometry(CORNER_TRIANGLES), boxMaterial(true, false));
    this.edges = new THREE.LineSegments(geometry(CORNER_EDGES), boxMaterial(false, false));
    this.faces.frustumCulled = false;
    this.edges.frustumCulled = false;
    this.plan = plan;
  }
  PlanBoxes.prototype.overlaid = function (on) {
    this.faces.material = boxMaterial(true, on);
    this.edges.material = boxMaterial(false, on);
  };

  const where = [0, 0, 0];
  const inConflict = new Uint8Array(n);
  const DARK = [0.15, 0.15, 0.15];

  // States of a box's tint: its UAV's colour, selected, in conflict, absent.
  const OWN = 0, SELECTED = 1, CONFLICT = 2, ABSENT = 3;
  PlanBoxes.prototype.update = function (time, selected) {
    const plan = this.plan;
    inConflict.fill(0);
    plan.conflicts.forEach(function (c) {
      if (time > c[2] && time < c[3]) { inConflict[c[0]] = 1; inConflict[c[1]] = 1; }
    });
    const out = this.position.array, local = this.local, tint = this.tint.array;
    let last = -1, present = false, tinted = false;
    for (let k = 0; k < this.count; ++k) {
      const i = this.owner[k];
      if (i !== last) { present = plan.tracks[i].at(time, where); last = i; }
      for (let v = 24 * k, end = v + 24; v < end; v += 3) {
        out[v] = local[v] + where[0];
        out[v + 1] = local[v + 1] + where[1];
        out[v + 2] = local[v + 2] + where[2];
      }
      const state = !present ? ABSENT : inConflict[i] ? CONFLICT : selected[i] ? SELECTED : OWN;
      if (state === this.state[k]) continue;
      this.state[k] = state;
      tinted = true;
      const c = state === CONFLICT ? RED : state === SELECTED ? DARK : [colours[i].r, colours[i].g, colours[i].b];
      for (let v = 32 * k, end = v + 32; v < end; v += 4) {
        tint[v] = c[0]; tint[v + 1] = c[1]; tint[v + 2] = c[2]; tint[v + 3] = state === ABSENT ? 0 : 1;
      }
    }
    this.position.needsUpdate = true;
    // Colours change only when a conflict begins or ends or the selection moves.
    if (tinted) this.tint.needsUpdate = true;
  };

  // Line segments through the points, coloured per UAV; at most `budget`
  // vertices in all, so long trajectories are drawn decimated.
  function polylines(pointLists, colourOf, budget, material) {
    let total = 0;
    pointLists.forEach(function (pts) { total += Math.max(pts.length - 1, 0) * 2; });
    const stride = Math.max(1, Math.ceil(total / budget));
    const pos = [], col = [];
    pointLists.forEach(function (pts, i) {
      const c = colourOf(i);
      let prev = null;
      for (let j = 0; j < pts.length; j = j + stride < pts.length - 1 ? j + stride : (j === pts.length - 1 ? pts.length : pts.length - 1)) {
        if (prev) { pos.push(prev[0], prev[1], prev[2], pts[j][0], pts[j][1], pts[j][2]); col.push(c.r, c.g, c.b, c.r, c.g, c.b); }
        prev = pts[j];
      }
    });
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute("color", new THREE.Float32BufferAttribute(col, 3));
    return new THREE.LineSegments(g, material);
  }

  function workspaceFrame() {
    const g = new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(wsMax.x - wsMin.x, wsMax.y - wsMin.y, wsMax.z - wsMin.z));
    const frame = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x999999 }));
    frame.position.copy(centre);
    return frame;
  }

  function floorGrid() {
    const size = Math.max(wsMax.x - wsMin.x, wsMax.y - wsMin.y);
    const grid = new THREE.GridHelper(size, 10, 0xdddddd, 0xeeeeee);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(centre.x, centre.y, wsMin.z);
    return grid;
  }

  // Where each conflict happened: the middle of the pair at its middle.
  function conflictMarkers(plan) {
    const pos = [], a = [0, 0, 0], b = [0, 0, 0];
    plan.conflicts.forEach(function (c) {
      const t = 0.5 * (c[2] + c[3]);
      plan.tracks[c[0]].at(t, a);
      plan.tracks[c[1]].at(t, b);
      pos.push(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
    });
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
    return new THREE.Points(g, new THREE.PointsMaterial({ color: 0xdd1111, size: 7, sizeAttenuation: false }));
  }

  const ghostMaterial = new THREE.LineBasicMaterial({ color: 0x888888, transparent: true, opacity: 0.35 });
  const pathMaterial = new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors });
  const ghosts = polylines(uavs.map(function (u) { return u.route; }), function () { return { r: 0.5, g: 0.5, b: 0.5 }; },
                           MAX_PATH_VERTICES, ghostMaterial);

  plans.forEach(function (plan) {
    plan.boxes = new PlanBoxes(plan);
    plan.paths = polylines(plan.trajectories.map(function (f) {
      const pts = [];
      for (let j = 0; j < f.length; j += 4) pts.push([f[j + 1], f[j + 2], f[j + 3]]);
      return pts;
    }), function (i) { return colours[i]; }, MAX_PATH_VERTICES / plans.length, pathMaterial);
    plan.markers = conflictMarkers(plan);
    plan.scene = new THREE.Scene();
    [workspaceFrame(), floorGrid(), plan.paths, plan.markers, plan.boxes.faces, plan.boxes.edges].forEach(function (o) { plan.scene.add(o); });
  });
  const ghostScene = new THREE.Scene();
  ghostScene.add(ghosts);
  marks.scene = performance.now();

  const labels = plans.map(function (plan) {
    const d = document.createElement("div");
    d.className = "view-label";
    d.textContent = plan.label;
    views.appendChild(d);
    return d;
  });

  let layout = "side";
  function overlay() { return layout === "overlay" && plans.length > 1; }

  function resize() {
    const w = views.clientWidth, h = views.clientHeight;
    renderer.setSize(w, h, false);
    const parts = overlay() ? 1 : plans.length;
    camera.aspect = (w / parts) / h;
    camera.updateProjectionMatrix();
    // The workspace's bounding sphere fits the narrower angle of view.
    const vertical = camera.fov * Math.PI / 180;
    const narrower = Math.min(vertical, 2 * Math.atan(Math.tan(vertical / 2) * camera.aspect));
    const away = camera.position.clone().sub(controls.target).normalize();
    camera.position.copy(controls.target).addScaledVector(away, 0.5 * diagonal / Math.sin(narrower / 2));
    controls.update();
    labels.forEach(function (d, k) {
      d.style.left = overlay() ? (4 + 160 * k) + "px" : (k * w / parts + 4) + "px";
      d.textContent = (overlay() && k === 1 ? "faded: " : "") + plans[k].label;
    });
    dirty = true;
  }
  window.addEventListener("resize", resize);

  const showGhosts = document.getElementById("ghosts");
  const showPaths = document.getElementById("paths");
  // Edges make a few boxes readable; hundreds of UAVs are dots at first
  // sight, and their edges would double the vertices of every frame.
  const showEdges = document.getElementById("edges");
  showEdges.checked = n <= 300;
  function edgesShown() {
    plans.forEach(function (plan) { plan.boxes.edges.visible = showEdges.checked; });
    dirty = true;
  }
  edgesShown();
  showEdges.addEventListener("change", edgesShown);

  function render() {
    const size = renderer.getSize(new THREE.Vector2());
    const w = size.x, h = size.y;
    renderer.setScissorTest(false);
    renderer.clear();
    renderer.setScissorTest(true);
    ghosts.visible = showGhosts.checked;
    plans.forEach(function (plan, k) {
      plan.paths.visible = showPaths.checked;
      const parts = overlay() ? 1 : plans.length;
      const x = overlay() ? 0 : Math.floor(k * w / parts);
      const vw = overlay() ? w : Math.floor(w / parts);
      renderer.setViewport(x, 0, vw, h);
      renderer.setScissor(x, 0, vw, h);
      if (k === 0 || !overlay()) renderer.render(ghostScene, camera);
      renderer.render(plan.scene, camera);
    });
  }

  // ------------------------------------------------------------ time --

  let time = t0, playing = false, rate = 1, lastFrame = null;
  const slider = document.getElementById("time");
  const clock = document.getElementById("clock");
  const playButton = document.getElementById("play");
  const cursors = [];
  let selectedUav = 0, selectedPair = null;
  const selected = new Uint8Array(n);

  function seek(t) {
    time = Math.min(Math.max(t, t0), t1);
    dirty = true;
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? "❚❚" : "▶";
    lastFrame = null;
  }
  playButton.addEventListener("click", function () { setPlaying(!playing); });
  document.addEventListener("keydown", function (e) {
    if (e.code === "Space" && e.target.tagName !== "SELECT") { e.preventDefault(); setPlaying(!playing); }
  });
  slider.addEventListener("input", function () { seek(t0 + (t1 - t0) * slider.value / 1000); });
  document.getElementById("rate").addEventListener("change", function (e) { rate = Number(e.target.value); });
  showGhosts.addEventListener("change", function () { dirty = true; });
  showPaths.addEventListener("change", function () { dirty = true; });
  const layoutSelect = document.getElementById("layout");
  if (plans.length < 2) document.getElementById("layout-box").style.display = "none";
  layoutSelect.addEventListener("change", function () {
    layout = layoutSelect.value;
    if (plans.length > 1) plans[1].boxes.overlaid(overlay());
    resize();
  });

  let frames = 0, workMs = 0;
  function frame(now) {
    if (playing) {
      if (lastFrame !== null) {
        time += (now - lastFrame) / 1000 * rate;
        if (time > t1) time = t0 + (time - t1) % (t1 - t0);
      }
      lastFrame = now;
      dirty = true;
    }
    if (dirty) {
      const began = performance.now();
      drawAt(time);
      workMs += performance.now() - began;
      dirty = false;
      if (playing && marks.played === undefined && time > t0) {
        marks.played = performance.now();
        setTimeout(buildPlots, 0);
      }
    }
    ++frames;
    requestAnimationFrame(frame);
  }

  // While playing, the slider, the clock and the plots' cursors move 4 times
  // a second, not every frame: the browser repaints the bounding box of all
  // that changed, and the 3D view with the panels beside it is nearly the
  // whole page, which in software costs more than drawing the frame.
  let lastReadout = -Infinity;
  function drawAt(t) {
    plans.forEach(function (plan) { plan.boxes.update(t, selected); });
    render();
    timelineCursor.style.transform = "translateX(" + ((t - t0) / (t1 - t0) * timelineWidth).toFixed(1) + "px)";
    const now = performance.now();
    if (!playing || now - lastReadout > 250) {
      slider.value = String(Math.round(1000 * (t - t0) / (t1 - t0)));
      clock.textContent = fmt(t, 2) + " s";
      cursors.forEach(function (c) { c(t); });
      lastReadout = now;
    }
  }

  // ------------------------------------------------------------ timeline --

  const timeline = document.getElementById("timeline");
  let timelineWidth = 1;
  function drawTimeline() {
    const w = timeline.clientWidth, h = timeline.clientHeight;
    timelineWidth = w;
    timeline.width = w;
    timeline.height = h;
    const ctx = timeline.getContext("2d");
    ctx.clearRect(0, 0, w, h);
    const row = h / plans.length;
    plans.forEach(function (plan, k) {
      ctx.fillStyle = "#f4f4f4";
      ctx.fillRect(0, k * row + 1, w, row - 2);
      ctx.fillStyle = "#d11";
      plan.conflicts.forEach(function (c) {
        const x0 = (c[2] - t0) / (t1 - t0) * w, x1 = (c[3] - t0) / (t1 - t0) * w;
        ctx.fillRect(x0, k * row + 2, Math.max(x1 - x0, 1.5), row - 4);
      });
      ctx.fillStyle = "#333";
      ctx.font = "11px sans-serif";
      ctx.fillText(plan.label + ": " + plan.conflicts.length + " conflicts", 4, k * row + row / 2 + 4);
    });
  }
  const timelineCursor = document.createElement("div");
  timelineCursor.className = "cursor";
  timelineCursor.style.bottom = "0";
  document.getElementById("timeline-box").appendChild(timelineCursor);
  timeline.addEventListener("click", function (e) {
    const r = timeline.getBoundingClientRect();
    seek(t0 + (e.clientX - r.left) / r.width * (t1 - t0));
  });

  // ------------------------------------------------------------ plots --

  // Conflict intervals of every plan, shaded on a plot.
  function shade(intervals) {
    return function (ctx, area, g) {
      ctx.fillStyle = "rgba(220, 20, 20, 0.13)";
      intervals.forEach(function (iv) {
        const x0 = g.toDomXCoord(iv[0]), x1 = g.toDomXCoord(iv[1]);
        ctx.fillRect(x0, area.y, Math.max(x1 - x0, 1), area.h);
      });
      const y = g.toDomYCoord(0);
      if (y >= area.y && y <= area.y + area.h) {
        ctx.strokeStyle = "#c00";
        ctx.beginPath(); ctx.moveTo(area.x, y); ctx.lineTo(area.x + area.w, y); ctx.stroke();
      }
    };
  }

  // A dygraph with a cursor line at the current time, kept in place by
  // moving a div (redrawing the graph every frame would cost far more).
  function timePlot(element, rows, labelsOf, options) {
    const g = new Dygraph(element, rows, Object.assign({
      labels: labelsOf, legend: "follow", labelsSeparateLines: true, connectSeparatedPoints: true,
      xlabel: "time (s)", axisLabelFontSize: 11, xLabelHeight: 14, yLabelWidth: 14, dateWindow: [t0, t1],
      animatedZooms: false, highlightCircleSize: 2, strokeWidth: 1.4,
    }, options));
    const line = document.createElement("div");
    line.className = "cursor";
    element.appendChild(line);
    cursors.push(function (t) { line.style.transform = "translateX(" + g.toDomXCoord(t).toFixed(1) + "px)"; });
    return g;
  }

  // Rows [t, series 1, series 2, ...] from several (times, values) series.
  function merged(series) {
    const byTime = new Map();
    series.forEach(function (s, k) {
      s.times.forEach(function (t, j) {
        if (!byTime.has(t)) byTime.set(t, new Array(series.length).fill(null));
        byTime.get(t)[k] = s.values[j];
      });
    });
    return Array.from(byTime.keys()).sort(function (a, b) { return a - b; }).map(function (t) { return [t].concat(byTime.get(t)); });
  }

  const planColours = ["#1f5fbf", "#e08a00"];
  const allConflicts = [];
  plans.forEach(function (plan) { plan.conflicts.forEach(function (c) { allConflicts.push([c[2], c[3]]); }); });

  function worstPlot() {
    timePlot(document.getElementById("plot-worst"),
             merged(plans.map(function (p) { return { times: p.margins.times, values: p.margins.worst }; })),
             ["t"].concat(plans.map(function (p) { return p.label; })),
             { ylabel: "margin (m)", colors: planColours, underlayCallback: shade(allConflicts) });
    document.getElementById("worst-note").textContent =
      "Below 0 (red line): two envelopes overlap, a conflict (shaded: the exact detector's intervals). Margins above " +
      fmt(data.reach, 2) + " m are not examined.";
  }

  // Pairs: every pair among any plan's closest, least margin first.
  const pairIndex = new Map();
  plans.forEach(function (plan, k) {
    plan.margins.pairs.forEach(function (p) {
      const key = p.a + "-" + p.b;
      if (!pairIndex.has(key)) pairIndex.set(key, { a: p.a, b: p.b, least: p.least, of: [] });
      const e = pairIndex.get(key);
      e.least = Math.min(e.least, p.least);
      e.of[k] = p;
    });
  });
  const pairs = Array.from(pairIndex.values()).sort(function (x, y) { return x.least - y.least; });
  const pairSelect = document.getElementById("pair");
  pairs.forEach(function (p, k) {
    const o = document.createElement("option");
    o.value = String(k);
    o.textContent = uavs[p.a].id + " – " + uavs[p.b].id + " (least " + fmt(p.least) + " m)";
    pairSelect.appendChild(o);
  });
  let pairPlot = null;
  function showPair(k) {
    selectedPair = pairs[k] || null;
    updateSelection();
    const element = document.getElementById("plot-pair");
    if (!selectedPair) { element.textContent = "No pair comes within " + fmt(data.reach, 2) + " m."; return; }
    const p = selectedPair;
    const series = plans.map(function (plan, j) {
      return { times: plan.margins.times, values: p.of[j] ? p.of[j].margin : plan.margins.times.map(function () { return null; }) };
    });
    const spans = [];
    plans.forEach(function (plan) {
      plan.conflicts.forEach(function (c) { if (c[0] === p.a && c[1] === p.b) spans.push([c[2], c[3]]); });
    });
    const rows = merged(series);
    if (pairPlot) pairPlot.updateOptions({ file: rows, underlayCallback: shade(spans) });
    else {
      pairPlot = timePlot(element, rows, ["t"].concat(plans.map(function (pl) { return pl.label; })),
                          { ylabel: "margin (m)", colors: planColours, underlayCallback: shade(spans) });
    }
  }
  pairSelect.addEventListener("change", function () { showPair(Number(pairSelect.value)); });

  // One UAV: speed (steps) with its nominal speed and bounds, altitude, costs.
  const uavSelect = document.getElementById("uav");
  uavs.forEach(function (u, i) {
    const o = document.createElement("option");
    o.value = String(i);
    o.textContent = u.id;
    uavSelect.appendChild(o);
  });
  let speedPlot = null, altitudePlot = null;
  function speedSeries(track) {
    const times = [], values = [];
    for (let j = 0; j + 1 < track.t.length; ++j) {
      const dt = track.t[j + 1] - track.t[j];
      const dx = track.p[3 * j + 3] - track.p[3 * j], dy = track.p[3 * j + 4] - track.p[3 * j + 1], dz = track.p[3 * j + 5] - track.p[3 * j + 2];
      times.push(track.t[j]);
      values.push(Math.sqrt(dx * dx + dy * dy + dz * dz) / dt);
    }
    times.push(track.end);
    values.push(values.length ? values[values.length - 1] : 0);
    return { times: times, values: values };
  }
  function altitudeSeries(track) {
    const times = [], values = [];
    for (let j = 0; j < track.t.length; ++j) { times.push(track.t[j]); values.push(track.p[3 * j + 2]); }
    return { times: times, values: values };
  }
  function showUav(i) {
    selectedUav = i;
    uavSelect.value = String(i);
    updateSelection();
    const u = uavs[i];
    const names = plans.map(function (p) { return p.label; });
    const speed = merged(plans.map(function (p) { return speedSeries(p.tracks[i]); })
      .concat([{ times: [u.start_time, u.eta], values: [u.nominal_speed, u.nominal_speed] }]));
    const altitude = merged(plans.map(function (p) { return altitudeSeries(p.tracks[i]); }));
    const bounds = function (ctx, area, g) {
      ctx.strokeStyle = "#888";
      ctx.setLineDash([4, 3]);
      [u.speed_min, u.speed_max].forEach(function (v) {
        const y = g.toDomYCoord(v);
        ctx.beginPath(); ctx.moveTo(area.x, y); ctx.lineTo(area.x + area.w, y); ctx.stroke();
      });
      ctx.setLineDash([]);
    };
    const speedLabels = ["t"].concat(names, ["nominal"]);
    const speedOptions = { file: speed, labels: speedLabels, underlayCallback: bounds,
                           valueRange: [0, u.speed_max * 1.1] };
    if (speedPlot) speedPlot.updateOptions(speedOptions);
    else {
      speedPlot = timePlot(document.getElementById("plot-speed"), speed, speedLabels, Object.assign({
        ylabel: "speed (m/s)", stepPlot: true, colors: planColours.slice(0, plans.length).concat(["#777"]),
        series: { nominal: { strokePattern: [2, 3], stepPlot: false } },
      }, speedOptions));
    }
    if (altitudePlot) altitudePlot.updateOptions({ file: altitude });
    else altitudePlot = timePlot(document.getElementById("plot-altitude"), altitude, ["t"].concat(names),
                                 { ylabel: "altitude z (m)", colors: planColours });
    const rows = plans.map(function (p) {
      const late = p.uav_late[i];
      return "<tr><td>" + escapeHtml(p.label) + "</td><td>" + fmt(p.uav_length[i]) + "</td><td>" + fmt(p.uav_speed[i]) +
        "</td><td class=\"" + (Math.abs(late) > 1e-6 ? "bad" : "good") + "\">" + fmt(late) + "</td><td>" +
        p.conflictsOf[i].length + "</td></tr>";
    }).join("");
    document.getElementById("uav-facts").innerHTML =
      "<table><tr><th>plan</th><th>length (m)</th><th>k·Δv² </th><th>late (s)</th><th>conflicts</th></tr>" + rows +
      "</table><p class=\"note\">nominal speed " + fmt(u.nominal_speed) + " m/s (dotted), bounds " + fmt(u.speed_min, 2) +
      "–" + fmt(u.speed_max, 2) + " m/s (dashed); ETA " + fmt(u.eta, 2) + " s</p>";
  }
  uavSelect.addEventListener("change", function () { showUav(Number(uavSelect.value)); });

  function updateSelection() {
    selected.fill(0);
    selected[selectedUav] = 1;
    if (selectedPair) { selected[selectedPair.a] = 1; selected[selectedPair.b] = 1; }
    dirty = true;
  }

  function escapeHtml(s) {
    return String(s).replace(/[&<>"]/g, function (c) { return { "&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&quot;" }[c]; });
  }

  function summary() {
    const rows = plans.map(function (p) {
      const late = p.uav_late.filter(function (x) { return Math.abs(x) > 1e-6; }).length;
      return "<tr><td>" + escapeHtml(p.label) + "</td><td class=\"" + (p.feasible ? "good" : "bad") + "\">" +
        (p.feasible ? "yes" : "no") + "</td><td>" + p.conflicts.length + "</td><td>" + late + "</td><td>" +
        fmt(p.cost.length) + "</td><td>" + fmt(p.cost.speed) + "</td><td>" + fmt(p.cost.eta) + "</td><td>" +
        fmt(p.cost.collision) + "</td><td><b>" + fmt(p.cost.total) + "</b></td></tr>";
    }).join("");
    document.getElementById("summary").innerHTML = n + " UAVs, presence " + scenario.presence +
      ". <table><tr><th>plan</th><th>feasible</th><th>conflicts</th><th>late UAVs</th><th>length</th><th>speed</th>" +
      "<th>eta</th><th>collision</th><th>cost</th></tr>" + rows + "</table>";
  }

  function conflictTable() {
    const list = [];
    plans.forEach(function (p, k) { p.conflicts.forEach(function (c) { list.push([k, c]); }); });
    const element = document.getElementById("conflicts");
    if (!list.length) { element.textContent = "None: every plan shown is conflict-free."; return; }
    const shown = list.slice(0, 500);
    element.innerHTML = "<table><tr><th>plan</th><th>pair</th><th>from (s)</th><th>to (s)</th><th>penetration (m)</th></tr>" +
      shown.map(function (e, j) {
        const c = e[1];
        return "<tr data-k=\"" + j + "\"><td>" + escapeHtml(plans[e[0]].label) + "</td><td>" + escapeHtml(uavs[c[0]].id) + " – " +
          escapeHtml(uavs[c[1]].id) + "</td><td>" + fmt(c[2], 2) + "</td><td>" + fmt(c[3], 2) + "</td><td>" + fmt(c[4]) + "</td></tr>";
      }).join("") + "</table>" + (list.length > shown.length ? "<p class=\"note\">first 500 of " + list.length + "</p>" : "");
    element.addEventListener("click", function (e) {
      const tr = e.target.closest("tr[data-k]");
      if (!tr) return;
      const c = shown[Number(tr.dataset.k)][1];
      const k = pairs.findIndex(function (p) { return p.a === c[0] && p.b === c[1]; });
      if (k >= 0) { pairSelect.value = String(k); showPair(k); }
      showUav(c[0]);
      setPlaying(false);
      seek(0.5 * (c[2] + c[3]));
    });
  }

  // ------------------------------------------------------------ start --

  // The 3D view first: it plays while the plots are built.
  summary();
  conflictTable();
  resize();
  drawTimeline();
  window.addEventListener("resize", drawTimeline);
  drawAt(time);
  marks.frame = performance.now();
  let plotsBuilt = false;
  function buildPlots() {
    if (plotsBuilt) return;
    plotsBuilt = true;
    worstPlot();
    showPair(0);
    showUav(selectedPair ? selectedPair.a : 0);
    marks.plots = performance.now();
  }
  setTimeout(buildPlots, 500);

  // FNV-1a over a grid of pixels of what is drawn now.
  function frameSignature() {
    drawAt(time);
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let hash = 2166136261;
    for (let k = 0; k < px.length; k += 4 * 7) { hash ^= px[k] ^ (px[k + 1] << 8) ^ (px[k + 2] << 16); hash = Math.imul(hash, 16777619) >>> 0; }
    return hash;
  }

  // Frames per second over `seconds` while playing, counted with
  // requestAnimationFrame; also the page's own work per drawn frame.
  function measureFps(seconds) {
    setPlaying(true);
    return new Promise(function (resolve) {
      const f0 = frames, w0 = workMs, began = performance.now();
      let drawn = 0;
      function count() {
        ++drawn;
        if (performance.now() - began < seconds * 1000) requestAnimationFrame(count);
        else {
          const elapsed = (performance.now() - began) / 1000;
          resolve({ fps: (frames - f0) / elapsed, frames: frames - f0, seconds: elapsed,
                    work_ms_per_frame: (workMs - w0) / Math.max(drawn, 1) });
        }
      }
      requestAnimationFrame(count);
    });
  }

  window.viewer = {
    uavs: n, plans: plans.length, start: t0, end: t1,
    time: function () { return time; },
    seek: seek,
    play: function () { setPlaying(true); },
    pause: function () { setPlaying(false); },
    playing: function () { return playing; },
    frameSignature: frameSignature,
    measureFps: measureFps,
    readyMs: performance.now(),
    marks: marks,
  };
  setPlaying(true);
  requestAnimationFrame(frame);
})();
