// followahead debug viewer: draws maps and plans from fa-server's own API. No dependencies, no build step.
// World coordinates are the map frame (metres, REP-103: x right, y up); screen coordinates are CSS pixels of
// the canvas (y down). window.__viewer exposes the state the browser test reads.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $('canvas');
  const ctx = canvas.getContext('2d');

  const COLORS = {
    low: [255, 190, 60], high: [80, 20, 140],  // ok edges, by mean value within this tree
    collision: '#dc1e1e', occluded: '#1e5ae6', path: '#006e00', prediction: '#e600c8',
    history: '#787878', robot: '#00aac8', goal: '#00c800',
  };
  const WALK_SPEED = 1.2;      // m/s given to a dragged walk (timestamps of the history)
  const WALK_SPACING = 0.25;   // metres between history samples of a dragged walk
  const HOVER_PX = 8;

  const state = {
    maps: [],
    map: null,          // {id, resolution, origin: {x, y, theta}, width, height, image: ImageBitmap}
    view: { cx: 0, cy: 0, scale: 40 },  // world point at the canvas centre, pixels per metre
    robot: null,        // {x, y, theta}
    history: [],        // [{t, x, y, theta?}]
    drag: null,
    response: null,     // last 200 answer of /v1/plan
    request: null,      // last request body sent (object), or null
    error: null,        // {status, title, detail, errors: [{pointer, detail}]}
    goalScreen: null,   // where the goal star was last drawn, canvas CSS pixels
    planCount: 0,
    pending: 0,
    hover: -1,
    valueRange: [0, 0],
  };

  // ---- coordinates --------------------------------------------------------------------------------------
  const size = () => ({ w: canvas.clientWidth, h: canvas.clientHeight });
  function worldToScreen(x, y) {
    const { w, h } = size();
    return { x: (x - state.view.cx) * state.view.scale + w / 2, y: h / 2 - (y - state.view.cy) * state.view.scale };
  }
  function screenToWorld(sx, sy) {
    const { w, h } = size();
    return { x: (sx - w / 2) / state.view.scale + state.view.cx, y: state.view.cy - (sy - h / 2) / state.view.scale };
  }
  // Positions the user makes are kept to the millimetre, so recorded requests read cleanly.
  const mm = (v) => Math.round(v * 1000) / 1000;
  function eventPoint(ev) {
    const r = canvas.getBoundingClientRect();
    return { x: ev.clientX - r.left, y: ev.clientY - r.top };
  }

  // ---- API ------------------------------------------------------------------------------------------------
  async function problemFrom(res) {
    let body = null;
    const text = await res.text();
    try { body = JSON.parse(text); } catch (_) { /* not JSON: keep the text */ }
    if (body && typeof body === 'object') {
      return { status: res.status, title: body.title || res.statusText, detail: body.detail || '',
               errors: Array.isArray(body.errors) ? body.errors : [], type: body.type || '' };
    }
    return { status: res.status, title: res.statusText || 'HTTP error', detail: text.slice(0, 300), errors: [] };
  }

  function showError(problem) {
    state.error = problem;
    const box = $('error');
    if (!problem) { box.hidden = true; return; }
    $('error-title').textContent = `${problem.status ? problem.status + ' ' : ''}${problem.title}`;
    $('error-detail').textContent = problem.detail || '';
    const list = $('error-list');
    list.replaceChildren();
    for (const e of problem.errors) {
      const li = document.createElement('li');
      const code = document.createElement('code');
      code.textContent = e.pointer === undefined ? '' : (e.pointer || '(root)');
      li.append(code, document.createTextNode(' ' + (e.detail || e.message || '')));
      list.append(li);
    }
    box.hidden = false;
  }

  async function loadMaps() {
    const res = await fetch('/v1/maps', { headers: { Accept: 'application/json' } });
    if (!res.ok) { showError(await problemFrom(res)); return; }
    const body = await res.json();
    state.maps = Array.isArray(body) ? body : (body.maps || []);
    const sel = $('map');
    for (const m of state.maps) {
      const opt = document.createElement('option');
      opt.value = m.id;
      opt.textContent = `${m.id} (${m.kind || 'grid'})`;
      sel.append(opt);
    }
    sel.dataset.count = String(state.maps.length);
  }

  async function selectMap(id) {
    state.map = null;
    state.response = null;
    $('map-info').textContent = '';
    if (!id) { fitView(); draw(); if (ready()) plan(); return; }
    const res = await fetch(`/v1/maps/${encodeURIComponent(id)}/image`);
    if (!res.ok) { showError(await problemFrom(res)); draw(); return; }
    const num = (name, dflt) => { const v = parseFloat(res.headers.get(name)); return Number.isFinite(v) ? v : dflt; };
    const image = await createImageBitmap(await res.blob());
    state.map = {
      id, image, width: image.width, height: image.height,
      resolution: num('X-Map-Resolution', 0.05),
      origin: { x: num('X-Map-Origin-X', 0), y: num('X-Map-Origin-Y', 0), theta: num('X-Map-Origin-Theta', 0) },
    };
    const m = state.map;
    $('map-info').textContent =
      `${m.width}×${m.height} cells, ${m.resolution} m, origin (${m.origin.x}, ${m.origin.y}); ` +
      `${(m.width * m.resolution).toFixed(1)} × ${(m.height * m.resolution).toFixed(1)} m`;
    fitView();
    draw();
    if (ready()) plan();
  }

  function options() {
    const num = (id) => { const v = Number($(id).value); return Number.isFinite(v) ? v : $(id).value; };
    const o = { method: $('opt-method').value, expansions: num('opt-expansions'), depth: num('opt-depth'),
                seed: num('opt-seed'), robot_radius: num('opt-robot-radius'),
                safety_margin: num('opt-safety-margin'), tree: 'full' };
    if ($('opt-predictor').value) o.predictor = $('opt-predictor').value;  // "": the method's own
    return o;
  }

  function buildRequest() {
    const req = { robot: state.robot, human: { history: state.history }, options: options() };
    if (state.map) req.map = { id: state.map.id };
    return req;
  }

  const ready = () => state.robot && state.history.length >= 2;

  // Sends `body` (a string, sent as is, so a hand-edited request reaches the server's own validation).
  async function sendPlan(body) {
    state.pending++;
    $('plan').disabled = true;
    try {
      const res = await fetch('/v1/plan', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body });
      if (!res.ok) {
        showError(await problemFrom(res));
        state.response = null;
        $('result').textContent = 'no plan (see the error above)';
      } else {
        showError(null);
        state.response = await res.json();
        state.planCount++;
        showResult();
      }
    } catch (e) {
      showError({ status: 0, title: 'request failed', detail: String(e), errors: [] });
    } finally {
      // A new answer (or none) invalidates the hovered node.
      state.hover = -1;
      $('tooltip').hidden = true;
      state.pending--;
      $('plan').disabled = false;
      draw();
    }
  }

  function plan() {
    if (!ready()) {
      showError({ status: 0, title: 'not ready', detail: 'place the robot and drag a walk of at least two samples', errors: [] });
      return Promise.resolve();
    }
    state.request = buildRequest();
    const text = JSON.stringify(state.request, null, 1);
    $('request-json').value = text;
    return sendPlan(text);
  }

  function sendJson() {
    const text = $('request-json').value;
    // Adopt what the JSON says (when it parses) so the drawing matches the request, then send the text as is.
    try { adoptRequest(JSON.parse(text)); } catch (_) { /* the server explains what is wrong */ }
    return sendPlan(text);
  }

  function adoptRequest(req) {
    if (!req || typeof req !== 'object') return;
    if (req.robot) state.robot = req.robot;
    if (req.human && Array.isArray(req.human.history)) state.history = req.human.history;
    const o = req.options || {};
    const set = (id, v) => { if (v !== undefined) $(id).value = v; };
    set('opt-method', o.method); set('opt-expansions', o.expansions); set('opt-depth', o.depth);
    set('opt-predictor', o.predictor); set('opt-seed', o.seed);
    set('opt-robot-radius', o.robot_radius); set('opt-safety-margin', o.safety_margin);
    const mapId = req.map && req.map.id ? req.map.id : '';
    if ((state.map ? state.map.id : '') !== mapId && [...$('map').options].some((op) => op.value === mapId)) {
      $('map').value = mapId;
      selectMap(mapId);
    }
  }

  function showResult() {
    const r = state.response;
    const rows = [['status', r.status + (r.reason ? ` (${r.reason})` : '')]];
    if (r.goal) rows.push(['goal', `x ${r.goal.x.toFixed(3)}, y ${r.goal.y.toFixed(3)}, θ ${r.goal.theta.toFixed(3)}`]);
    if (r.value !== undefined && r.value !== null) rows.push(['value', Number(r.value).toFixed(4)]);
    const s = r.stats || {};
    rows.push(['search', `${s.expansions} expansions, ${s.nodes} nodes, ${s.collisions} collisions, ${s.occlusions} occlusions`]);
    if (s.plan_ms !== undefined) rows.push(['time', `${Number(s.plan_ms).toFixed(2)} ms, map cache ${s.map_cache}`]);
    const table = document.createElement('table');
    for (const [k, v] of rows) {
      const tr = table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    $('result').replaceChildren(table);
    $('result').className = '';
  }

  // ---- view -----------------------------------------------------------------------------------------------
  function fitBounds(minX, minY, maxX, maxY) {
    const { w, h } = size();
    const bw = Math.max(maxX - minX, 1), bh = Math.max(maxY - minY, 1);
    state.view.scale = Math.min(w / bw, h / bh) * 0.92;
    state.view.cx = (minX + maxX) / 2;
    state.view.cy = (minY + maxY) / 2;
  }

  function fitView() {
    const m = state.map;
    if (m) {
      const corners = [[0, 0], [m.width, 0], [0, m.height], [m.width, m.height]].map(([i, j]) => mapCellToWorld(m, i, j));
      fitBounds(Math.min(...corners.map((c) => c.x)), Math.min(...corners.map((c) => c.y)),
                Math.max(...corners.map((c) => c.x)), Math.max(...corners.map((c) => c.y)));
    } else {
      fitBounds(-4, -4, 4, 4);
    }
  }

  function fitPlan() {
    const pts = [];
    if (state.robot) pts.push(state.robot);
    pts.push(...state.history);
    const r = state.response;
    if (r && r.tree && r.tree.nodes) for (const n of r.tree.nodes) pts.push(n.robot);
    if (r && r.human_prediction) pts.push(...r.human_prediction);
    if (!pts.length) return;
    const xs = pts.map((p) => p.x), ys = pts.map((p) => p.y);
    fitBounds(Math.min(...xs) - 1, Math.min(...ys) - 1, Math.max(...xs) + 1, Math.max(...ys) + 1);
    draw();
  }

  // Map-frame point of the image corner at column i, row j counted from the image's top.
  function mapCellToWorld(m, i, j) {
    const u = i * m.resolution, v = (m.height - j) * m.resolution;
    const c = Math.cos(m.origin.theta), s = Math.sin(m.origin.theta);
    return { x: m.origin.x + c * u - s * v, y: m.origin.y + s * u + c * v };
  }

  function zoomAt(sx, sy, factor) {
    const before = screenToWorld(sx, sy);
    state.view.scale = Math.min(Math.max(state.view.scale * factor, 0.5), 2000);
    const after = screenToWorld(sx, sy);
    state.view.cx += before.x - after.x;
    state.view.cy += before.y - after.y;
    draw();
  }

  // ---- drawing --------------------------------------------------------------------------------------------
  function resize() {
    const dpr = window.devicePixelRatio || 1;
    const { w, h } = size();
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
    draw();
  }

  // The API's node value is already the mean backed-up value w/n (the own value when never visited).
  const meanValue = (n) => n.value;
  function rampColor(t) {
    t = Math.min(Math.max(t, 0), 1);
    const c = COLORS.low.map((a, k) => Math.round(a + (COLORS.high[k] - a) * t));
    return `rgb(${c[0]},${c[1]},${c[2]})`;
  }

  function line(a, b, color, width) {
    const p = worldToScreen(a.x, a.y), q = worldToScreen(b.x, b.y);
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(p.x, p.y);
    ctx.lineTo(q.x, q.y);
    ctx.stroke();
  }

  function disc(p, r, color, outline) {
    const s = worldToScreen(p.x, p.y);
    ctx.fillStyle = color;
    ctx.beginPath();
    ctx.arc(s.x, s.y, r, 0, 2 * Math.PI);
    ctx.fill();
    if (outline) { ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.stroke(); }
  }

  function heading(p, theta, len) {
    const s = worldToScreen(p.x, p.y);
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(s.x, s.y);
    ctx.lineTo(s.x + Math.cos(theta) * len, s.y - Math.sin(theta) * len);
    ctx.stroke();
  }

  function star(s, outer, color) {
    ctx.beginPath();
    for (let k = 0; k < 10; k++) {
      const r = k % 2 === 0 ? outer : outer * 0.45;
      const a = -Math.PI / 2 + (k * Math.PI) / 5;
      const x = s.x + r * Math.cos(a), y = s.y + r * Math.sin(a);
      if (k === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.closePath();
    ctx.fillStyle = color;
    ctx.fill();
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    ctx.stroke();
  }

  function drawGridLines() {
    const { w, h } = size();
    const tl = screenToWorld(0, 0), br = screenToWorld(w, h);
    let step = 1;
    while (step * state.view.scale < 25) step *= 2;
    ctx.strokeStyle = '#e4e4e4';
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let x = Math.ceil(tl.x / step) * step; x < br.x; x += step) {
      const s = worldToScreen(x, 0).x; ctx.moveTo(s, 0); ctx.lineTo(s, h);
    }
    for (let y = Math.ceil(br.y / step) * step; y < tl.y; y += step) {
      const s = worldToScreen(0, y).y; ctx.moveTo(0, s); ctx.lineTo(w, s);
    }
    ctx.stroke();
  }

  function drawScaleBar() {
    const { h } = size();
    const nice = [0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500];
    const m = nice.find((v) => v * state.view.scale >= 60) || nice[nice.length - 1];
    const len = m * state.view.scale;
    ctx.fillStyle = '#ffffffd8';
    ctx.fillRect(6, h - 36, len + 12, 30);
    ctx.fillStyle = '#000';
    ctx.fillRect(12, h - 15, len, 5);
    ctx.font = '12px system-ui, sans-serif';
    ctx.fillText(`${m} m`, 12, h - 20);
  }

  function draw() {
    const dpr = window.devicePixelRatio || 1;
    const { w, h } = size();
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, w, h);
    drawGridLines();

    const m = state.map;
    if (m) {
      // image pixel (i, j) -> world: origin + R(theta) (i res, (height - j) res); then world -> screen.
      const s = state.view.scale;
      const o = worldToScreen(m.origin.x, m.origin.y);
      ctx.save();
      ctx.translate(o.x, o.y);
      ctx.rotate(-m.origin.theta);
      ctx.scale(s * m.resolution, s * m.resolution);
      ctx.translate(0, -m.height);
      ctx.imageSmoothingEnabled = state.view.scale * m.resolution < 1;
      ctx.drawImage(m.image, 0, 0);
      ctx.restore();
    }

    const r = state.response;
    const nodes = r && r.tree && Array.isArray(r.tree.nodes) ? r.tree.nodes : [];
    // Shading spans the 5th..95th percentile of the ok values, as the server's PNG does (outliers aside).
    const values = nodes.filter((n) => n.parent !== null && n.status === 'ok' && Number.isFinite(meanValue(n)))
      .map(meanValue).sort((x, y) => x - y);
    const vmin = values.length ? values[Math.floor(values.length * 0.05)] : 0;
    const vmax = values.length ? values[Math.floor((values.length - 1) * 0.95)] : 0;
    state.valueRange = [vmin, vmax];
    $('value-range').textContent = values.length ? `edge shading: value ${vmin.toFixed(2)} … ${vmax.toFixed(2)} (p5…p95)` : '';
    const byId = new Map(nodes.map((n) => [n.id, n]));
    const edgeWidth = Math.min(Math.max(state.view.scale * 0.02, 1), 3);
    for (const status of ['ok', 'occluded', 'collision']) {
      for (const n of nodes) {
        if (n.status !== status || n.parent === null) continue;
        const p = byId.get(n.parent);
        if (!p) continue;
        const color = status === 'ok' ? rampColor(vmax > vmin ? (meanValue(n) - vmin) / (vmax - vmin) : 1)
          : status === 'collision' ? COLORS.collision : COLORS.occluded;
        line(p.robot, n.robot, color, edgeWidth);
      }
    }
    if (r && Array.isArray(r.path)) {
      for (let i = 1; i < r.path.length; i++) line(r.path[i - 1], r.path[i], COLORS.path, edgeWidth * 2.5);
    }
    if (state.hover >= 0 && nodes[state.hover]) disc(nodes[state.hover].robot, 6, '#ffffff00', true);

    for (const p of state.history) disc(p, 3, COLORS.history);
    const pred = r && Array.isArray(r.human_prediction) ? r.human_prediction : [];
    for (let i = 1; i < pred.length; i++) { line(pred[i - 1], pred[i], COLORS.prediction, 2); disc(pred[i], 3, COLORS.prediction); }
    if (pred.length) { disc(pred[0], 6, COLORS.prediction, true); heading(pred[0], pred[0].theta, 12); }
    else if (state.history.length) disc(state.history[state.history.length - 1], 6, COLORS.prediction, true);
    if (state.drag && state.drag.kind === 'person') {
      ctx.strokeStyle = COLORS.history; ctx.lineWidth = 1; ctx.setLineDash([4, 3]);
      ctx.beginPath();
      state.drag.points.forEach((p, i) => { const s = worldToScreen(p.x, p.y); if (i) ctx.lineTo(s.x, s.y); else ctx.moveTo(s.x, s.y); });
      ctx.stroke(); ctx.setLineDash([]);
    }

    if (state.robot) {
      const rad = Math.max(5, 0.3 * state.view.scale);
      disc(state.robot, Math.min(rad, 14), COLORS.robot, true);
      heading(state.robot, state.robot.theta, Math.min(rad, 14) * 1.8);
    }

    state.goalScreen = null;
    if (r && r.goal) {
      const g = worldToScreen(r.goal.x, r.goal.y);
      const outer = Math.min(Math.max(state.view.scale * 0.25, 9), 22);
      ctx.strokeStyle = COLORS.path; ctx.lineWidth = 2; ctx.beginPath();
      ctx.moveTo(g.x + Math.cos(r.goal.theta) * outer, g.y - Math.sin(r.goal.theta) * outer);
      ctx.lineTo(g.x + Math.cos(r.goal.theta) * outer * 1.8, g.y - Math.sin(r.goal.theta) * outer * 1.8);
      ctx.stroke();
      star(g, outer, COLORS.goal);
      state.goalScreen = { x: g.x, y: g.y };
    }
    canvas.dataset.goalX = state.goalScreen ? state.goalScreen.x.toFixed(2) : '';
    canvas.dataset.goalY = state.goalScreen ? state.goalScreen.y.toFixed(2) : '';
    canvas.dataset.planCount = String(state.planCount);
    drawScaleBar();
  }

  // ---- hover ----------------------------------------------------------------------------------------------
  function nearestNode(sx, sy) {
    const r = state.response;
    if (!r || !r.tree || !r.tree.nodes) return -1;
    let best = -1, bestD = HOVER_PX * HOVER_PX;
    r.tree.nodes.forEach((n, i) => {
      const s = worldToScreen(n.robot.x, n.robot.y);
      const d = (s.x - sx) ** 2 + (s.y - sy) ** 2;
      if (d <= bestD) { bestD = d; best = i; }
    });
    return best;
  }

  function showHover(p) {
    const i = nearestNode(p.x, p.y);
    const tip = $('tooltip');
    if (i !== state.hover) { state.hover = i; draw(); }
    if (i < 0) { tip.hidden = true; return; }
    const n = state.response.tree.nodes[i];
    const f = (v) => (typeof v === 'number' ? v.toFixed(3) : String(v));
    tip.textContent = [`node ${n.id}  depth ${n.depth}  ${n.status}`, `visits ${n.visits}`,
      `value ${f(n.value)} (mean w/n)`, `robot ${f(n.robot.x)}, ${f(n.robot.y)}, θ ${f(n.robot.theta)}`,
      n.human ? `human ${f(n.human.x)}, ${f(n.human.y)}` : ''].filter(Boolean).join('\n');
    tip.hidden = false;
    // Keep the tooltip inside the canvas: flip to the left of / above the cursor near the far edges.
    const { w, h } = size();
    const left = p.x + 14 + tip.offsetWidth > w ? p.x - 14 - tip.offsetWidth : p.x + 14;
    const top = p.y + 10 + tip.offsetHeight > h ? p.y - 10 - tip.offsetHeight : p.y + 10;
    tip.style.left = `${Math.max(0, left)}px`;
    tip.style.top = `${Math.max(0, top)}px`;
    tip.dataset.node = String(n.id);
  }

  // ---- input ----------------------------------------------------------------------------------------------
  const tool = () => document.querySelector('input[name=tool]:checked').value;

  function walkFromPoints(points) {
    // Resample the drag every WALK_SPACING metres; timestamps at WALK_SPEED, strictly increasing.
    const out = [];
    let last = null, t = 0;
    for (const p of points) {
      if (!last) { out.push({ t: 0, x: mm(p.x), y: mm(p.y) }); last = p; continue; }
      const d = Math.hypot(p.x - last.x, p.y - last.y);
      if (d >= WALK_SPACING) { t += d / WALK_SPEED; out.push({ t: mm(t), x: mm(p.x), y: mm(p.y) }); last = p; }
    }
    for (let i = 0; i < out.length; i++) {
      const a = out[Math.max(i - 1, 0)], b = out[Math.min(i + 1, out.length - 1)];
      if (a !== b) out[i].theta = mm(Math.atan2(b.y - a.y, b.x - a.x));
    }
    return out;
  }

  canvas.addEventListener('contextmenu', (ev) => ev.preventDefault());
  canvas.addEventListener('pointerdown', (ev) => {
    const p = eventPoint(ev);
    canvas.setPointerCapture(ev.pointerId);
    const w = screenToWorld(p.x, p.y);
    if (ev.button === 1 || ev.button === 2 || tool() === 'pan') {
      state.drag = { kind: 'pan', last: p };
    } else if (tool() === 'robot') {
      const walk = state.history;
      const theta = walk.length >= 2 && walk[walk.length - 1].theta !== undefined ? walk[walk.length - 1].theta : 0;
      state.robot = { x: mm(w.x), y: mm(w.y), theta: mm(theta) };
      state.drag = { kind: 'robot', start: p };
    } else {
      state.drag = { kind: 'person', points: [w] };
    }
    draw();
  });
  canvas.addEventListener('pointermove', (ev) => {
    const p = eventPoint(ev);
    const w = screenToWorld(p.x, p.y);
    $('cursor').textContent = `x ${w.x.toFixed(2)}  y ${w.y.toFixed(2)}`;
    const d = state.drag;
    if (!d) { showHover(p); return; }
    if (d.kind === 'pan') {
      state.view.cx -= (p.x - d.last.x) / state.view.scale;
      state.view.cy += (p.y - d.last.y) / state.view.scale;
      d.last = p;
    } else if (d.kind === 'robot') {
      if (Math.hypot(p.x - d.start.x, p.y - d.start.y) > 6) {
        state.robot.theta = mm(Math.atan2(-(p.y - d.start.y), p.x - d.start.x));
      }
    } else {
      d.points.push(w);
    }
    draw();
  });
  canvas.addEventListener('pointerup', (ev) => {
    const d = state.drag;
    state.drag = null;
    if (!d) return;
    if (d.kind === 'person') {
      const p = eventPoint(ev);
      d.points.push(screenToWorld(p.x, p.y));
      const walk = walkFromPoints(d.points);
      if (walk.length >= 2) state.history = walk;
      else showError({ status: 0, title: 'walk too short', detail: `drag at least ${2 * WALK_SPACING} m`, errors: [] });
    }
    draw();
    if (d.kind !== 'pan' && $('auto-plan').checked && ready()) plan();
  });
  canvas.addEventListener('pointerleave', () => { $('tooltip').hidden = true; });
  canvas.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    const p = eventPoint(ev);
    zoomAt(p.x, p.y, Math.exp(-ev.deltaY * 0.0015));
  }, { passive: false });
  canvas.addEventListener('keydown', (ev) => {
    if (ev.key === 'f') { fitView(); draw(); }
    if (ev.key === 't') fitPlan();
    if (ev.key === '+' || ev.key === '=') { const { w, h } = size(); zoomAt(w / 2, h / 2, 1.25); }
    if (ev.key === '-') { const { w, h } = size(); zoomAt(w / 2, h / 2, 0.8); }
  });

  $('map').addEventListener('change', (ev) => selectMap(ev.target.value));
  $('plan').addEventListener('click', () => plan());
  $('fit').addEventListener('click', () => { fitView(); draw(); });
  $('fit-plan').addEventListener('click', () => fitPlan());
  $('clear').addEventListener('click', () => {
    state.robot = null; state.history = []; state.response = null; showError(null);
    $('result').textContent = 'Place the robot and drag a person\'s walk.'; draw();
  });
  $('send-json').addEventListener('click', () => sendJson());
  $('load-json').addEventListener('change', async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    $('request-json').value = await file.text();
    ev.target.value = '';
    sendJson();
  });
  for (const id of ['opt-method', 'opt-expansions', 'opt-depth', 'opt-predictor', 'opt-seed', 'opt-robot-radius',
                    'opt-safety-margin']) {
    $(id).addEventListener('change', () => { if ($('auto-plan').checked && ready()) plan(); });
  }
  window.addEventListener('resize', resize);

  window.__viewer = {
    state, worldToScreen, screenToWorld, plan, selectMap, fitView, fitPlan,
    get ready() { return document.body.dataset.ready === 'true'; },
  };

  resize();
  fitView();
  draw();
  loadMaps().finally(() => { document.body.dataset.ready = 'true'; });
})();
