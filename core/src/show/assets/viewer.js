// graspless plan viewer. Reads the plan view (JSON in #plan-data) and draws it with three.js:
// the table, the object in its pose, fingers coloured by mode with force arrows, support contacts,
// the motion; a step slider, play/pause, a stability chart and a table of steps. `#step=N` selects
// step N (without it: the first failing step, else step 0). World frame: z up, the table is z = 0,
// lengths in metres. Steps, motions and fingers are numbered from 0, as in the plan file and the
// step table of `graspless plan` / `run`.
(function () {
  'use strict';
  const errors = [];
  const report = (msg) => {
    errors.push(String(msg));
    const box = document.getElementById('errors');
    box.textContent = errors.join('\n');
    box.hidden = false;
    document.body.dataset.errors = String(errors.length);
  };
  document.body.dataset.errors = '0';
  // Errors before this script (the three.js script) were collected by the page's first script.
  (window.grasplessErrors || []).forEach(report);
  window.addEventListener('error', (e) => report(e.message || e));
  window.addEventListener('unhandledrejection', (e) => report(e.reason));

  const D = JSON.parse(document.getElementById('plan-data').textContent);
  const C = JSON.parse(document.getElementById('plan-colours').textContent);
  const steps = D.steps;
  const n = steps.length;
  const $ = (id) => document.getElementById(id);
  const fmt = (v, d) => (v === null || v === undefined ? '-' : v.toFixed(d));
  // Stabilities and forces as the tables print them (graspless::numeric::human).
  const num = (v) => (v === 0 || (Math.abs(v) >= 1e-2 && Math.abs(v) < 1e7) ? v.toFixed(3) : v.toExponential(2));
  // Largest and smallest of long arrays without spreading them into arguments (a plan may have
  // more steps than a call may have arguments).
  const maxOf = (xs, init) => xs.reduce((m, x) => (x > m ? x : m), init);
  const minOf = (xs, init) => xs.reduce((m, x) => (x < m ? x : m), init);
  const firstFail = steps.findIndex((s) => !s.meets);

  // ---------- side panel: status, table of steps ----------
  $('title').textContent = D.task;
  const achieved = steps.some((s) => s.stability === null) ? null : minOf(steps.map((s) => s.stability), Infinity);
  const failing = steps.filter((s) => !s.meets).length;
  const notExecuting = steps.filter((s) => s.executes === false).length;
  $('summary').textContent = n === 0
    ? 'no plan: the planner found none, so there are no steps to show (the object is drawn alone)'
    : (D.found ? 'plan found' : 'no plan') + ' · ' + n + ' steps · cost ' + fmt(D.cost, 3) + ' · ' +
      D.mode_switches + ' mode switches · ' + (achieved === null ? 'no admissible modes at some steps'
      : 'stability at least ' + num(achieved)) + ' (required > ' + num(D.min_stability) + ')' +
      (failing ? ' · ' + failing + (failing === 1 ? ' step fails' : ' steps fail') : '') +
      (notExecuting ? ' · ' + notExecuting + (notExecuting === 1 ? ' step does' : ' steps do') + ' not execute in the model' : '');
  if (!D.found) $('summary').classList.add('fail');
  $('slider').max = String(Math.max(0, n - 1));
  for (const id of ['prev', 'next', 'play', 'slider']) $(id).disabled = n === 0;

  const chip = (s) => {
    const span = document.createElement('span');
    span.className = 'chip';
    span.style.background = s.colour;
    span.textContent = s.modes;
    return span;
  };
  const forcesText = (s) =>
    s.fingers.map((f) => (f.force === null ? '-' : num(f.force))).join(' ');
  // The motion as the step table prints it: index, primitive, parameters, angle, (k+1/K).
  const motionText = (s) =>
    s.motion + ' ' + s.primitive + (s.label ? ' ' + s.label : '') +
    (Math.abs(s.angle_deg) > 1e-9 && s.instant > 0 && s.instant + 1 < s.instants ? ', at ' + s.angle_deg.toFixed(1) + ' deg' : '') +
    ' (' + (s.instant + 1) + '/' + s.instants + ')';
  // The execution model's verdict as the step table prints it.
  const execText = (s) => (s.executes === true ? 'yes' : s.executes === false ? 'NO' : '-');
  const tbody = $('steps').querySelector('tbody');
  const rows = steps.map((s, i) => {
    const tr = document.createElement('tr');
    const cell = (text) => {
      const td = document.createElement('td');
      if (typeof text === 'string') td.textContent = text; else td.appendChild(text);
      tr.appendChild(td);
      return td;
    };
    cell(String(i));
    cell(s.motion + ' ' + s.primitive + ' ' + (s.instant + 1) + '/' + s.instants).title = motionText(s);
    cell(chip(s));
    cell(forcesText(s));
    cell(s.stability === null || s.stability === undefined ? '-' : num(s.stability));
    cell(s.switched.length ? String(s.switched.length) : '');
    const exec = cell(execText(s));
    if (s.executes === false) { exec.className = 'noexec'; exec.title = s.execution_problems.join('; '); }
    if (!s.meets) tr.classList.add('fail');
    tr.addEventListener('click', () => go(i));
    tbody.appendChild(tr);
    return tr;
  });

  // ---------- stability chart ----------
  const chart = $('chart');
  const dpr = window.devicePixelRatio || 1;
  const CW = chart.clientWidth || 400, CH = chart.clientHeight || 140;
  chart.width = Math.round(CW * dpr);
  chart.height = Math.round(CH * dpr);
  const zTop = maxOf(steps.map((s) => s.stability || 0), D.min_stability) * 1.15 || 1;
  const X0 = 34, X1 = CW - 8;
  const chartX = (i) => X0 + (n > 1 ? i / (n - 1) : 0.5) * (X1 - X0);
  const chartY = (z) => CH - 18 - (z / zTop) * (CH - 30);
  // Everything but the cursor is painted once into an offscreen canvas (a step change then costs
  // the same on a plan of any length).
  let chartStatic = null;
  function drawChart(current) {
    const g = chart.getContext('2d');
    if (!chartStatic) {
      chartStatic = document.createElement('canvas');
      chartStatic.width = chart.width;
      chartStatic.height = chart.height;
      paintChart(chartStatic.getContext('2d'));
    }
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.clearRect(0, 0, chart.width, chart.height);
    g.drawImage(chartStatic, 0, 0);
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    if (n > 0) {
      g.strokeStyle = '#0a0';
      g.lineWidth = 1.5;
      g.beginPath();
      g.moveTo(chartX(current), chartY(zTop));
      g.lineTo(chartX(current), chartY(0));
      g.stroke();
    }
  }
  function paintChart(g) {
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const half = n > 1 ? (chartX(1) - chartX(0)) / 2 : 10;
    steps.forEach((s, i) => {
      g.globalAlpha = 0.35;
      g.fillStyle = s.colour;
      g.fillRect(chartX(i) - half, chartY(zTop), 2 * half, chartY(0) - chartY(zTop));
    });
    g.globalAlpha = 1;
    g.strokeStyle = '#444';
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(X0, chartY(zTop));
    g.lineTo(X0, chartY(0));
    g.lineTo(X1, chartY(0));
    g.stroke();
    g.fillStyle = '#333';
    g.font = '10px sans-serif';
    g.fillText(num(zTop), 2, chartY(zTop) + 8);
    g.fillText('0', 22, chartY(0) + 3);
    // Ticks where a motion starts, numbered when there is room.
    let lastLabel = -Infinity;
    steps.forEach((s, i) => {
      if (s.instant !== 0) return;
      const x = chartX(i);
      g.fillStyle = '#333';
      g.fillRect(x - 0.5, chartY(0), 1, 4);
      if (x - lastLabel > 18) { g.fillText(String(s.motion), x - 3, CH - 4); lastLabel = x; }
    });
    // Required stability.
    g.strokeStyle = C.fail;
    g.setLineDash([5, 4]);
    g.beginPath();
    g.moveTo(X0, chartY(D.min_stability));
    g.lineTo(X1, chartY(D.min_stability));
    g.stroke();
    g.setLineDash([]);
    g.fillStyle = C.fail;
    g.textAlign = 'right';
    const below = chartY(D.min_stability) + 11;
    g.fillText('required > ' + num(D.min_stability), X1, below < chartY(0) - 2 ? below : chartY(D.min_stability) - 3);
    g.textAlign = 'left';
    // Stability line, failing steps as crosses, mode switches as triangles on top.
    g.strokeStyle = '#111';
    g.lineWidth = 2;
    g.beginPath();
    let pen = false;
    steps.forEach((s, i) => {
      if (s.stability === null) { pen = false; return; }
      if (pen) g.lineTo(chartX(i), chartY(s.stability)); else g.moveTo(chartX(i), chartY(s.stability));
      pen = true;
    });
    g.stroke();
    // A step with a stability between steps without one has no line to it: a dot.
    const has = (i) => i >= 0 && i < n && steps[i].stability !== null;
    g.fillStyle = '#111';
    steps.forEach((s, i) => {
      if (has(i) && !has(i - 1) && !has(i + 1)) {
        g.beginPath(); g.arc(chartX(i), chartY(s.stability), 2.5, 0, 2 * Math.PI); g.fill();
      }
    });
    steps.forEach((s, i) => {
      const x = chartX(i);
      if (!s.meets) {
        g.strokeStyle = C.fail;
        const y = s.stability === null ? chartY(0) - 6 : chartY(s.stability);
        g.beginPath(); g.moveTo(x - 4, y - 4); g.lineTo(x + 4, y + 4); g.moveTo(x + 4, y - 4); g.lineTo(x - 4, y + 4); g.stroke();
      }
      if (s.executes === false) {
        g.fillStyle = C.noexec;
        g.fillRect(x - 2.5, chartY(0) - 6, 5, 5);
      }
      if (s.switched.length) {
        g.fillStyle = '#000';
        const y = chartY(zTop) + 1;
        g.beginPath(); g.moveTo(x - 4, y); g.lineTo(x + 4, y); g.lineTo(x, y + 7); g.fill();
      }
    });
  }
  chart.addEventListener('click', (e) => {
    if (n === 0) return;
    const r = chart.getBoundingClientRect();
    const x = (e.clientX - r.left) * (CW / r.width);
    const i = Math.round((x - X0) / (X1 - X0) * (n - 1));
    go(Math.max(0, Math.min(n - 1, i)));
  });

  // ---------- 3D view ----------
  const T = window.THREE;
  const view = $('view');
  const canvas = $('gl');
  let renderer = null;
  try {
    renderer = new T.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    $('nogl').hidden = false;
  }
  const scene = new T.Scene();
  scene.background = new T.Color(0xf4f6f8);
  scene.add(new T.HemisphereLight(0xffffff, 0x8899aa, 1.6));
  const sun = new T.DirectionalLight(0xffffff, 1.4);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  // Table grid sized to every pose of the plan, cell a round number of metres.
  const xs = steps.map((s) => s.position[0]), ys = steps.map((s) => s.position[1]);
  const lo = [minOf(xs, Infinity), minOf(ys, Infinity)], hi = [maxOf(xs, -Infinity), maxOf(ys, -Infinity)];
  if (n === 0) { lo[0] = lo[1] = hi[0] = hi[1] = 0; }
  const span = Math.max(hi[0] - lo[0], hi[1] - lo[1]) + 3 * D.size;
  const raw = span / 12;
  const p10 = Math.pow(10, Math.floor(Math.log10(raw)));
  const cell = [1, 2, 5, 10].map((m) => m * p10).find((c) => c >= raw);
  const cells = Math.ceil(span / cell / 2) * 2;
  const grid = new T.GridHelper(cells * cell, cells, 0x8a96a3, 0xc9d1d9);
  grid.rotation.x = Math.PI / 2;
  const mid = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2];
  grid.position.set(Math.round(mid[0] / cell) * cell, Math.round(mid[1] / cell) * cell, 0);
  scene.add(grid);
  // A fine grid under the object when the camera follows it (the plan's grid may be far coarser).
  const fineRaw = D.size / 2;
  const fineP10 = Math.pow(10, Math.floor(Math.log10(fineRaw)));
  const fineCell = [1, 2, 5, 10].map((m) => m * fineP10).find((c) => c >= fineRaw);
  const fineGrid = new T.GridHelper(fineCell * 16, 16, 0x9aa5b1, 0xd5dbe1);
  fineGrid.rotation.x = Math.PI / 2;
  fineGrid.position.z = 0.0005 * D.size;
  scene.add(fineGrid);
  const length = (m) => (m >= 1 ? +m.toPrecision(3) + ' m' : m >= 0.01 ? +(m * 100).toPrecision(3) + ' cm' : +(m * 1000).toPrecision(3) + ' mm');
  const scaleText = () => 'grid cell ' + length(follow ? fineCell : cell) + ', object ' + length(D.size);
  const camera = new T.PerspectiveCamera(40, 1, D.size / 100, Math.max(D.size * 500, span * 20));
  camera.up.set(0, 0, 1);

  // The object: translucent faces, hull edges; fingers, arrows and supports ride in its frame.
  const body = new T.Group();
  scene.add(body);
  // A non-convex object: a hull face that is only partly real surface (listed with its real
  // triangles in D.material) is drawn faint, its real surface as the object.
  const tri = [];
  const faint = [];
  D.faces.forEach((f, k) => {
    const fan = [];
    for (let i = 1; i + 1 < f.length; i++) for (const v of [f[0], f[i], f[i + 1]]) fan.push(...D.vertices[v]);
    const real = D.material ? D.material[k] : null;
    if (real) {
      faint.push(...fan);
      for (const t of real) for (const p of t) tri.push(...p);
    } else tri.push(...fan);
  });
  // Its concave parts (mesh triangles inside the hull), seen through the faint faces.
  for (const t of D.concave || []) for (const p of t) tri.push(...p);
  const translucent = (positions, opacity) => {
    const g = new T.BufferGeometry();
    g.setAttribute('position', new T.Float32BufferAttribute(positions, 3));
    g.computeVertexNormals();
    return new T.Mesh(g, new T.MeshLambertMaterial({ color: 0xb8c4d6, transparent: true, opacity, depthWrite: false, side: T.DoubleSide }));
  };
  body.add(translucent(tri, 0.72));
  if (faint.length) body.add(translucent(faint, 0.18));
  // Hull edges: dark where real surface runs along them, faint where the hull bridges a gap.
  const lines = (pairs, options) => {
    const epos = [];
    for (const [a, b] of pairs) epos.push(...D.vertices[a], ...D.vertices[b]);
    const egeom = new T.BufferGeometry();
    egeom.setAttribute('position', new T.Float32BufferAttribute(epos, 3));
    return new T.LineSegments(egeom, new T.LineBasicMaterial(options));
  };
  body.add(lines(D.edges, { color: 0x1d2733 }));
  if (D.bridges) body.add(lines(D.bridges, { color: 0x8a96a3, transparent: true, opacity: 0.45 }));

  const r = D.size * 0.035;
  const ball = new T.SphereGeometry(1, 20, 14);
  const stick = new T.CylinderGeometry(1, 1, 1, 12);
  const mat = (c, o) => new T.MeshLambertMaterial(Object.assign({ color: new T.Color(c) }, o || {}));
  const M = { position: mat(C.position), force: mat(C.force), none: mat(C.none), stick: mat(C.sticking), slide: mat(C.sliding), halo: new T.MeshBasicMaterial({ color: 0xffd400, wireframe: true, transparent: true, opacity: 0.6 }), edge: mat(C.motion) };
  const transient = new T.Group(); // per-step parts in the object frame
  body.add(transient);
  const worldParts = new T.Group(); // per-step parts in the world frame
  scene.add(worldParts);
  const V = (a) => new T.Vector3(a[0], a[1], a[2]);
  const Q = (a) => new T.Quaternion(a[1], a[2], a[3], a[0]); // plan files write [w, x, y, z]
  const sphere = (p, radius, m) => { const s = new T.Mesh(ball, m); s.position.copy(p); s.scale.setScalar(radius); return s; };
  const rod = (a, b, radius, m) => {
    const s = new T.Mesh(stick, m);
    const d = b.clone().sub(a);
    s.position.copy(a).addScaledVector(d, 0.5);
    s.scale.set(radius, d.length(), radius);
    s.quaternion.setFromUnitVectors(new T.Vector3(0, 1, 0), d.normalize());
    return s;
  };
  const cone = new T.CylinderGeometry(0, 1, 1, 16);
  // A solid arrow from `from` along unit `dir`, `len` long (head included), shaft `radius` thick.
  const arrow = (from, dir, len, radius, m) => {
    const g = new T.Group();
    const head = Math.min(len * 0.45, radius * 5);
    const neck = from.clone().addScaledVector(dir, len - head);
    if (len - head > 1e-9) g.add(rod(from, neck, radius, m));
    const c = new T.Mesh(cone, m);
    c.position.copy(neck).addScaledVector(dir, head / 2);
    c.scale.set(radius * 2.4, head, radius * 2.4);
    c.quaternion.setFromUnitVectors(new T.Vector3(0, 1, 0), dir);
    g.add(c);
    return g;
  };
  const labels = $('labels');
  let tags = []; // [object-frame point, element]

  function buildStep(s) {
    transient.clear();
    labels.textContent = '';
    tags = [];
    const arrowMax = D.size * 0.6;
    s.fingers.forEach((f, k) => {
      const p = V(f.point);
      const m = f.mode === null ? M.none : M[f.mode];
      transient.add(sphere(p, r, m));
      if (s.switched.includes(k)) transient.add(sphere(p, r * 1.9, M.halo));
      const tag = document.createElement('div');
      tag.className = 'tag ' + (f.mode || 'none');
      tag.textContent = 'f' + k + (f.force !== null ? ' ' + num(f.force) + ' N' : f.mode === 'position' ? ' P' : '');
      labels.appendChild(tag);
      if (f.mode === 'force' && f.force !== null) {
        const len = Math.max(r * 1.5, arrowMax * f.force / D.max_normal_force);
        const dir = V(f.normal).normalize();
        const tail = p.clone().addScaledVector(dir, -(len + r));
        transient.add(arrow(tail, dir, len, r * 0.5, M.force));
        tags.push([tail, tag]);
      } else {
        tags.push([p.clone().addScaledVector(V(f.normal), -2.5 * r), tag]);
      }
    });
    for (const c of s.supports) transient.add(sphere(V(c.point), r * 0.8, c.sliding ? M.slide : M.stick));
    if (s.edge) transient.add(rod(V(D.vertices[s.edge[0]]), V(D.vertices[s.edge[1]]), r * 0.45, M.edge));
    if (s.about !== null) transient.add(sphere(V(D.vertices[s.about]), r * 1.3, M.edge));
  }

  function placeWorldParts(s) {
    worldParts.clear();
    const world = (p) => p.clone().applyQuaternion(body.quaternion).add(body.position);
    if (s.direction) {
      const d = V(s.direction);
      worldParts.add(arrow(body.position.clone().addScaledVector(d, D.size * 0.1), d, D.size * 0.7, r * 0.6, M.edge));
    }
    for (const c of s.supports) {
      if (!c.sliding || !c.velocity) continue;
      worldParts.add(arrow(world(V(c.point)), V(c.velocity), D.size * 0.3, r * 0.3, M.slide));
    }
    if (s.center && s.turn_deg !== null) {
      // An arc about the rotation axis through the motion's angle, starting beside the object.
      const dx = s.position[0] - s.center[0], dy = s.position[1] - s.center[1];
      const start = Math.hypot(dx, dy) > 1e-9 ? Math.atan2(dy, dx) : 0;
      const rad = Math.hypot(dx, dy) + D.size * 0.8;
      const pts = [];
      for (let i = 0; i <= 24; i++) {
        const a = start + (s.turn_deg * Math.PI / 180) * (i / 24);
        pts.push(new T.Vector3(s.center[0] + rad * Math.cos(a), s.center[1] + rad * Math.sin(a), 0.002));
      }
      worldParts.add(new T.Line(new T.BufferGeometry().setFromPoints(pts), new T.LineBasicMaterial({ color: new T.Color(C.motion) })));
      const end = pts[24], before = pts[22];
      worldParts.add(arrow(before, end.clone().sub(before).normalize(), end.distanceTo(before), r * 0.4, M.edge));
    }
  }

  // Between two poses the object moves along the screw that takes one to the other (Chasles): a
  // rotation about a fixed line plus a shift along it. A tumble or tilt is then a rotation about its
  // edge and a pivot one about the vertical through its vertex, so the object never dips into the
  // table; a slide is a straight shift.
  function screw(a, b, s, outQ, outP) {
    const qa = Q(a.quaternion), qb = Q(b.quaternion);
    const pa = V(a.position), pb = V(b.position);
    const dq = qb.clone().multiply(qa.clone().invert());
    if (dq.w < 0) dq.set(-dq.x, -dq.y, -dq.z, -dq.w);
    const sinHalf = Math.hypot(dq.x, dq.y, dq.z);
    const theta = 2 * Math.atan2(sinHalf, dq.w);
    if (theta < 1e-9) {
      outQ.slerpQuaternions(qa, qb, s);
      outP.lerpVectors(pa, pb, s);
      return;
    }
    const u = new T.Vector3(dq.x, dq.y, dq.z).divideScalar(sinHalf);
    const t = pb.clone().sub(pa.clone().applyQuaternion(dq)); // x -> R x + t takes a to b
    const along = u.clone().multiplyScalar(t.dot(u));
    const across = t.clone().sub(along);
    // The axis' point c with (I - R) c = across and c perpendicular to u.
    const c = across.clone().add(u.clone().cross(across).multiplyScalar(1 / Math.tan(theta / 2))).multiplyScalar(0.5);
    const qs = new T.Quaternion().setFromAxisAngle(u, s * theta);
    outQ.copy(qs).multiply(qa);
    outP.copy(pa).sub(c).applyQuaternion(qs).add(c).addScaledVector(along, s);
  }
  function setPose(i, frac) {
    screw(steps[i], steps[Math.min(i + 1, n - 1)], frac, body.quaternion, body.position);
    body.updateMatrixWorld(true);
    placeWorldParts(steps[i]);
  }

  // Camera: an oblique corner view of the whole plan, or following the object (the default when
  // the plan travels far compared with the object's size).
  const controls = new T.OrbitControls(camera, canvas);
  let follow = span > 8 * D.size;
  let lastTarget = null;
  function frameCamera() {
    const target = follow && n > 0 ? body.position.clone() : new T.Vector3(mid[0], mid[1], D.size * 0.4);
    const distance = follow ? D.size * 3.2 : Math.max(span * 0.9, D.size * 3);
    camera.position.set(target.x + distance * 0.55, target.y - distance * 0.75, target.z + distance * 0.5);
    controls.target.copy(target);
    controls.update();
    lastTarget = null;
    $('follow').textContent = follow ? 'whole plan' : 'follow object';
    fineGrid.visible = follow;
    grid.visible = !follow;
    $('scale').textContent = scaleText();
  }
  $('follow').addEventListener('click', () => { follow = !follow; frameCamera(); });
  function followObject() {
    if (!follow || n === 0) return;
    // Keep the camera's offset from the object as the object moves.
    if (lastTarget) {
      const delta = body.position.clone().sub(lastTarget);
      camera.position.add(delta);
      controls.target.add(delta);
    }
    lastTarget = body.position.clone();
    fineGrid.position.x = Math.round(body.position.x / fineCell) * fineCell;
    fineGrid.position.y = Math.round(body.position.y / fineCell) * fineCell;
  }

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    if (renderer) renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);

  function render() {
    if (!renderer) return;
    followObject();
    controls.update();
    renderer.render(scene, camera);
    const w = view.clientWidth, h = view.clientHeight;
    const v = new T.Vector3();
    for (const [p, el] of tags) {
      v.copy(p).applyMatrix4(body.matrixWorld).project(camera);
      el.style.left = ((v.x + 1) / 2 * w).toFixed(1) + 'px';
      el.style.top = ((1 - v.y) / 2 * h).toFixed(1) + 'px';
      el.hidden = v.z > 1;
    }
  }

  // ---------- stepping ----------
  let current = -1;
  let playing = false;
  let clock = 0; // plan time in steps while playing
  function showInfo(s) {
    const info = $('info');
    info.textContent = '';
    const line = (k, v) => {
      const row = document.createElement('div');
      const b = document.createElement('b');
      b.textContent = k;
      row.appendChild(b);
      if (typeof v === 'string') row.appendChild(document.createTextNode(v)); else row.appendChild(v);
      info.appendChild(row);
    };
    line('step', s.index + ' (steps 0-' + (n - 1) + ')');
    line('motion', motionText(s));
    line('contacts', s.contacts + ' (support: ' + s.support + ', ' + s.supports.length + ' contacts, ' + s.supports.filter((c) => c.sliding).length + ' sliding)');
    line('modes', chip(s));
    line('forces (N)', forcesText(s));
    line('stability', s.stability === null ? 'none: no admissible mode vector (this instant fails)' : num(s.stability) + (s.meets ? '' : ' (fails: the plan requires ' + (D.min_stability > 0 ? D.min_stability : 'more than 0') + ')'));
    line('mode switches', s.switched.length ? s.switched.map((k) => 'f' + k).join(', ') : 'none');
    const why = document.createElement('span');
    why.textContent = s.executes === true ? 'executes in the execution model'
      : s.executes === false ? 'does NOT execute in the execution model: ' + s.execution_problems.join('; ')
      : 'no execution record';
    if (s.executes === false) why.className = 'noexec';
    line('execution', why);
    info.classList.toggle('fail', !s.meets);
  }
  function go(i, fromPlay) {
    if (n === 0) return;
    i = Math.max(0, Math.min(n - 1, i | 0));
    if (!fromPlay) { playing = false; clock = i; $('play').textContent = 'play'; }
    if (i !== current) {
      if (current >= 0) rows[current].classList.remove('current');
      current = i;
      rows[i].classList.add('current');
      rows[i].scrollIntoView({ block: 'nearest' });
      $('slider').value = String(i);
      $('stepno').textContent = i + ' / ' + (n - 1);
      buildStep(steps[i]);
      showInfo(steps[i]);
      drawChart(i);
      const hash = '#step=' + i;
      if (location.hash !== hash) history.replaceState(null, '', hash);
      document.body.dataset.step = String(i);
    }
    if (!fromPlay) setPose(i, 0);
  }
  const fromHash = () => {
    const m = /step=(-?\d+)/.exec(location.hash);
    return m ? parseInt(m[1], 10) : Math.max(0, firstFail);
  };
  $('prev').addEventListener('click', () => go(current - 1));
  $('next').addEventListener('click', () => go(current + 1));
  $('slider').addEventListener('input', (e) => go(parseInt(e.target.value, 10)));
  $('play').addEventListener('click', () => {
    playing = !playing;
    if (playing && current >= n - 1) clock = 0;
    $('play').textContent = playing ? 'pause' : 'play';
  });
  window.addEventListener('hashchange', () => go(fromHash()));
  window.addEventListener('keydown', (e) => {
    const tag = e.target && e.target.tagName;
    // The slider moves itself with the arrow keys, and a focused button clicks itself on space.
    if ((e.key === 'ArrowRight' || e.key === 'ArrowLeft') && tag === 'INPUT') return;
    if (e.key === ' ' && (tag === 'BUTTON' || tag === 'INPUT')) return;
    if (e.key === 'ArrowRight') go(current + 1);
    else if (e.key === 'ArrowLeft') go(current - 1);
    else if (e.key === ' ') { e.preventDefault(); $('play').click(); }
  });

  let last = null;
  function frame(t) {
    if (playing && last !== null) {
      clock = Math.min(n - 1, clock + (t - last) / 1000 * 2.0);
      const i = Math.floor(clock);
      go(i, true);
      setPose(i, clock - i);
      if (clock >= n - 1) { playing = false; $('play').textContent = 'play'; }
    }
    last = t;
    render();
    document.body.dataset.ready = '1';
    requestAnimationFrame(frame);
  }
  resize();
  if (n === 0) {
    // No steps: the object in its model frame, resting on its lowest point.
    body.position.set(0, 0, -minOf(D.vertices.map((v) => v[2]), Infinity));
    $('info').textContent = 'This plan has no steps: no plan was found.';
    $('info').classList.add('fail');
    drawChart(0);
  }
  go(fromHash());
  frameCamera();
  requestAnimationFrame(frame);
  // For tests: the height (m) of the lowest hull vertex in the pose a fraction `s` of the way from
  // step `i` to step `i + 1`, as playing draws it.
  window.grasplessViewer = {
    steps: n,
    size: D.size,
    lowestAt(i, s) {
      setPose(i, s);
      return minOf(D.vertices.map((v) => V(v).applyQuaternion(body.quaternion).add(body.position).z), Infinity);
    },
  };
})();
