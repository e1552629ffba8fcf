// graspless plan viewer. Reads the plan view (JSON in #plan-data) and draws it with three.js:
// the table, the object in its pose, fingers coloured by mode with force arrows, support contacts,
// the motion; a step slider, play/pause, a stability chart and a table of steps. `#step=N` selects
// step N. World frame: z up, the table is z = 0, lengths in metres.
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

  // ---------- side panel: status, table of steps ----------
  $('title').textContent = D.task;
  $('summary').textContent =
    (D.found ? 'plan found' : 'no plan') + ' · ' + n + ' steps · cost ' + fmt(D.cost, 3) +
    ' · ' + D.mode_switches + ' mode switches · min stability ' + fmt(D.min_stability, 3);
  if (!D.found) $('summary').classList.add('fail');
  $('slider').max = String(Math.max(0, n - 1));

  const chip = (s) => {
    const span = document.createElement('span');
    span.className = 'chip';
    span.style.background = s.colour;
    span.textContent = s.modes;
    return span;
  };
  const forcesText = (s) =>
    s.fingers.map((f) => (f.force === null ? '-' : f.force.toFixed(2))).join(' ');
  const tbody = $('steps').querySelector('tbody');
  const rows = steps.map((s, i) => {
    const tr = document.createElement('tr');
    const cells = [String(i), String(s.motion + 1), s.primitive, s.instant + '/' + s.instants];
    for (const c of cells) {
      const td = document.createElement('td');
      td.textContent = c;
      tr.appendChild(td);
    }
    const tm = document.createElement('td');
    tm.appendChild(chip(s));
    tr.appendChild(tm);
    for (const c of [forcesText(s), fmt(s.stability, 3), s.switched.length ? String(s.switched.length) : '']) {
      const td = document.createElement('td');
      td.textContent = c;
      tr.appendChild(td);
    }
    if (s.stability === null) tr.classList.add('fail');
    tr.addEventListener('click', () => go(i));
    tbody.appendChild(tr);
    return tr;
  });

  // ---------- stability chart ----------
  const chart = $('chart');
  const zTop = Math.max(D.min_stability, ...steps.map((s) => s.stability || 0)) * 1.15 || 1;
  const chartX = (i) => 34 + (n > 1 ? (i / (n - 1)) : 0.5) * (chart.width - 44);
  const chartY = (z) => chart.height - 18 - (z / zTop) * (chart.height - 30);
  function drawChart(current) {
    const g = chart.getContext('2d');
    g.clearRect(0, 0, chart.width, chart.height);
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
    g.moveTo(34, chartY(zTop));
    g.lineTo(34, chartY(0));
    g.lineTo(chart.width - 6, chartY(0));
    g.stroke();
    g.fillStyle = '#333';
    g.font = '10px sans-serif';
    g.fillText(zTop.toFixed(2), 2, chartY(zTop) + 8);
    g.fillText('0', 22, chartY(0) + 3);
    g.fillText('step', chart.width - 30, chart.height - 4);
    // Required stability.
    g.strokeStyle = C.fail;
    g.setLineDash([5, 4]);
    g.beginPath();
    g.moveTo(34, chartY(D.min_stability));
    g.lineTo(chart.width - 6, chartY(D.min_stability));
    g.stroke();
    g.setLineDash([]);
    g.fillStyle = C.fail;
    g.fillText('min ' + D.min_stability.toFixed(2), 38, chartY(D.min_stability) - 3);
    // Stability line, failing steps as crosses.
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
    g.lineWidth = 2;
    steps.forEach((s, i) => {
      if (s.stability === null) {
        g.strokeStyle = C.fail;
        const x = chartX(i), y = chartY(0) - 6;
        g.beginPath(); g.moveTo(x - 4, y - 4); g.lineTo(x + 4, y + 4); g.moveTo(x + 4, y - 4); g.lineTo(x - 4, y + 4); g.stroke();
      }
      if (s.switched.length) {
        g.fillStyle = '#000';
        const x = chartX(i), y = chartY(zTop) + 1;
        g.beginPath(); g.moveTo(x - 4, y); g.lineTo(x + 4, y); g.lineTo(x, y + 7); g.fill();
      }
    });
    g.strokeStyle = '#0a0';
    g.lineWidth = 1.5;
    g.beginPath();
    g.moveTo(chartX(current), chartY(zTop));
    g.lineTo(chartX(current), chartY(0));
    g.stroke();
  }
  chart.addEventListener('click', (e) => {
    const r = chart.getBoundingClientRect();
    const x = (e.clientX - r.left) * (chart.width / r.width);
    let best = 0;
    steps.forEach((_, i) => { if (Math.abs(chartX(i) - x) < Math.abs(chartX(best) - x)) best = i; });
    go(best);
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
  const camera = new T.PerspectiveCamera(40, 1, D.size / 100, D.size * 500);
  camera.up.set(0, 0, 1);
  scene.add(new T.HemisphereLight(0xffffff, 0x8899aa, 1.6));
  const sun = new T.DirectionalLight(0xffffff, 1.4);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  // Table grid sized to every pose of the plan, cell a round number of metres.
  const lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
  for (const s of steps) for (const k of [0, 1]) { lo[k] = Math.min(lo[k], s.position[k]); hi[k] = Math.max(hi[k], s.position[k]); }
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
  const cellText = cell >= 1 ? cell + ' m' : cell >= 0.01 ? Math.round(cell * 1000) / 10 + ' cm' : Math.round(cell * 1e4) / 10 + ' mm';
  $('scale').textContent = 'grid cell ' + cellText;

  // The object: translucent faces, hull edges; fingers, arrows and supports ride in its frame.
  const body = new T.Group();
  scene.add(body);
  const tri = [];
  for (const f of D.faces) for (let i = 1; i + 1 < f.length; i++) for (const v of [f[0], f[i], f[i + 1]]) tri.push(...D.vertices[v]);
  const geom = new T.BufferGeometry();
  geom.setAttribute('position', new T.Float32BufferAttribute(tri, 3));
  geom.computeVertexNormals();
  const faces = new T.Mesh(geom, new T.MeshLambertMaterial({ color: 0xb8c4d6, transparent: true, opacity: 0.72, depthWrite: false, side: T.DoubleSide }));
  body.add(faces);
  const epos = [];
  for (const [a, b] of D.edges) epos.push(...D.vertices[a], ...D.vertices[b]);
  const egeom = new T.BufferGeometry();
  egeom.setAttribute('position', new T.Float32BufferAttribute(epos, 3));
  body.add(new T.LineSegments(egeom, new T.LineBasicMaterial({ color: 0x1d2733 })));

  const r = D.size * 0.035;
  const ball = new T.SphereGeometry(1, 20, 14);
  const stick = new T.CylinderGeometry(1, 1, 1, 12);
  const mat = (c, o) => new T.MeshLambertMaterial(Object.assign({ color: new T.Color(c) }, o || {}));
  const M = { position: mat(C.position), force: mat(C.force), none: mat(C.none), stick: mat(C.sticking), slide: mat(C.sliding), halo: new T.MeshBasicMaterial({ color: 0xffd400, wireframe: true }), edge: mat(C.motion) };
  const transient = new T.Group(); // per-step parts in the object frame
  body.add(transient);
  const worldParts = new T.Group(); // per-step parts in the world frame
  scene.add(worldParts);
  const V = (a) => new T.Vector3(a[0], a[1], a[2]);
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
    worldParts.clear();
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
      tag.textContent = 'f' + (k + 1) + (f.force !== null ? ' ' + f.force.toFixed(2) + ' N' : f.mode === 'position' ? ' P' : '');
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
    for (const c of s.supports) {
      const p = V(c.point);
      transient.add(sphere(p, r * 0.8, c.sliding ? M.slide : M.stick));
    }
    if (s.edge) {
      transient.add(rod(V(D.vertices[s.edge[0]]), V(D.vertices[s.edge[1]]), r * 0.45, M.edge));
    }
    if (s.about !== null) transient.add(sphere(V(D.vertices[s.about]), r * 1.3, M.edge));
  }

  function placeWorldParts(s, pos) {
    worldParts.clear();
    const pose = (p) => p.clone().applyQuaternion(body.quaternion).add(body.position);
    if (s.direction) {
      const d = V(s.direction);
      worldParts.add(arrow(pos.clone().addScaledVector(d, D.size * 0.1), d, D.size * 0.7, r * 0.6, M.edge));
    }
    for (const c of s.supports) {
      if (!c.sliding || !c.velocity) continue;
      const p = pose(V(c.point));
      worldParts.add(arrow(p, V(c.velocity), D.size * 0.3, r * 0.3, M.slide));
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

  // Camera: looking at the plan's middle from an oblique corner.
  const controls = new T.OrbitControls(camera, canvas);
  const target = new T.Vector3(mid[0], mid[1], D.size * 0.3);
  const distance = Math.max(span * 0.75, D.size * 2.6);
  camera.position.set(mid[0] + distance * 0.55, mid[1] - distance * 0.75, distance * 0.55);
  controls.target.copy(target);
  controls.update();

  const q0 = new T.Quaternion(), q1 = new T.Quaternion();
  function setPose(i, frac) {
    const a = steps[i], b = steps[Math.min(i + 1, n - 1)];
    q0.set(a.quaternion[1], a.quaternion[2], a.quaternion[3], a.quaternion[0]);
    q1.set(b.quaternion[1], b.quaternion[2], b.quaternion[3], b.quaternion[0]);
    body.quaternion.slerpQuaternions(q0, q1, frac);
    body.position.lerpVectors(V(a.position), V(b.position), frac);
    body.updateMatrixWorld(true);
    placeWorldParts(a, body.position);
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
      b.textContent = k + ' ';
      row.appendChild(b);
      if (typeof v === 'string') row.appendChild(document.createTextNode(v)); else row.appendChild(v);
      info.appendChild(row);
    };
    line('step', s.index + ' of ' + (n - 1) + ' · motion ' + (s.motion + 1) + ' · instant ' + s.instant + '/' + s.instants);
    line('primitive', s.primitive + (s.label ? ' (' + s.label + ')' : ''));
    line('modes', chip(s));
    line('forces (N)', forcesText(s));
    line('stability', s.stability === null ? 'none: no admissible mode vector (this instant fails)' : s.stability.toFixed(3) + (s.stability < D.min_stability ? ' (below the required ' + D.min_stability + ')' : ''));
    line('mode switches', s.switched.length ? s.switched.map((k) => 'f' + (k + 1)).join(', ') : 'none');
    const sliding = s.supports.filter((c) => c.sliding).length;
    line('support', s.supports.length + ' contacts, ' + sliding + ' sliding');
    info.classList.toggle('fail', s.stability === null);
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
    const m = /step=(\d+)/.exec(location.hash);
    return m ? parseInt(m[1], 10) : 0;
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
    // No steps (the planner found no plan): the object in its model frame, resting on its lowest point.
    body.position.set(0, 0, -Math.min(...D.vertices.map((v) => v[2])));
    $('info').textContent = 'This plan has no steps: no plan was found.';
    $('info').classList.add('fail');
    drawChart(0);
  }
  go(fromHash());
  requestAnimationFrame(frame);
})();
