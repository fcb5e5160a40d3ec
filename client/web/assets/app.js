// kvp-web's page: the fleet, the requests, one request's plan (an SVG per revision, rendered
// once by the server) with the executed path and the current step highlighted by toggling CSS
// classes on the SVG's element ids, and its step log. Every list that grows with the fleet or
// the plan (fleet, queues, requests, branches, step log) draws only its visible rows; a plan
// over kvp-web's --svg-max-nodes is not drawn (the page offers its SVG as a download).
'use strict';

// Long tasks (> 50 ms on the main thread) since the page began, for tests/web/bench_web.py.
window.kvpLongTasks = [];
try {
  new PerformanceObserver((l) => { for (const e of l.getEntries()) window.kvpLongTasks.push([e.startTime, e.duration]); })
    .observe({ type: 'longtask', buffered: true });
} catch (e) { /* not supported: no figure */ }

const ROW = 20;  // px, the rows of the virtual lists (app.css)
const $ = (sel) => document.querySelector(sel);
const state = {
  fleet: null, requests: [], selected: null, detail: null,
  plans: new Map(),     // revision -> plan JSON of the selected request
  svgs: new Map(),      // revision -> {text, hash} of the selected request's SVGs
  shownRev: 0, pinnedRev: false, applied: new Map(), cancelAllowed: false, svgMaxNodes: 3000,
  showing: null,        // {key, done}: the revision being fetched and drawn
  healthLoaded: null,   // the promise of /api/health (cancel right, --svg-max-nodes)
};

async function getJson(url) {
  const r = await fetch(url, { cache: 'no-store' });
  if (!r.ok) throw new Error(url + ': ' + r.status);
  return r.json();
}
const q = (id) => encodeURIComponent(id);
function fmtTime(t) { return t > 0 ? new Date(t * 1000).toISOString().slice(11, 23) : ''; }
function fmtSecs(s) { return s > 0 ? s.toFixed(1) : ''; }
function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

// A list that keeps only the rows in view (plus a margin) in the DOM.
class VirtualList {
  constructor(box, renderRow) {
    this.box = box; this.spacer = box.querySelector('.spacer'); this.render = renderRow;
    this.items = []; this.drawn = new Map();
    box.addEventListener('scroll', () => this.draw());
  }
  set(items) { this.items = items; this.drawn.forEach((e) => e.remove()); this.drawn.clear(); this.draw(); }
  draw() {
    this.spacer.style.height = (this.items.length * ROW) + 'px';
    const first = Math.max(0, Math.floor(this.box.scrollTop / ROW) - 10);
    const last = Math.min(this.items.length, Math.ceil((this.box.scrollTop + this.box.clientHeight) / ROW) + 10);
    for (const [i, e] of this.drawn) if (i < first || i >= last) { e.remove(); this.drawn.delete(i); }
    for (let i = first; i < last; ++i) {
      if (this.drawn.has(i)) continue;
      const row = this.render(this.items[i], i);
      row.classList.add('row');
      row.style.top = (i * ROW) + 'px';
      this.box.appendChild(row);
      this.drawn.set(i, row);
    }
  }
  scrollTo(i) {
    const top = i * ROW;
    if (top < this.box.scrollTop || top > this.box.scrollTop + this.box.clientHeight - ROW)
      this.box.scrollTop = Math.max(0, top - this.box.clientHeight / 2);
  }
}

const requestList = new VirtualList($('#requests'), (r) => {
  const row = el('div');
  row.dataset.id = r.id;
  if (r.id === state.selected) row.classList.add('selected');
  const pos = r.queue_position > 0 ? ` (#${r.queue_position})` : '';
  for (const [text, cls] of [[r.id, 'id'], [r.state, 'state state-' + r.state], [r.robot_id + pos, ''],
    [String(r.revision), ''], [Math.round(r.progress * 100) + '%', ''], [fmtSecs(r.duration), '']]) {
    row.appendChild(el('span', cls, text));
  }
  row.title = r.reason || '';
  row.addEventListener('click', () => select(r.id));
  return row;
});

// A plan's node by step id (built once per plan JSON).
function nodeOf(plan, step) {
  if (!plan) return null;
  if (!plan.byStep) plan.byStep = new Map(plan.nodes.map((n) => [n.step_id, n]));
  return plan.byStep.get(step) || null;
}

const branchList = new VirtualList($('#branches'), (b) => {
  const node = nodeOf(state.plans.get(b.revision), b.step_id);
  const sensed = node ? node.sensed || node.label : '';
  const row = el('div', 'outcome-' + b.outcome, `r${b.revision}:${b.step_id} ${sensed} = ${b.outcome}`);
  row.dataset.sensed = sensed; row.dataset.outcome = b.outcome; row.dataset.ref = `r${b.revision}:${b.step_id}`;
  const s = branchList.sensedOf && branchList.sensedOf.get(sensed);
  if (s) row.title = `sensed by r${s.revision}:${s.step_id} ${s.action} at ${fmtTime(s.end)}`;
  return row;
});

const stepLog = new VirtualList($('#steplog'), (s, i) => {
  const row = el('div', s.state);
  row.dataset.ref = `r${s.revision}:${s.step_id}`;
  const dur = s.end > 0 ? (s.end - s.start).toFixed(2) : '';
  for (const text of [String(i + 1), row.dataset.ref, [s.action, ...s.arguments].join(' '),
    `${s.robot_id}/${s.role}`, fmtTime(s.start), fmtTime(s.end), dur, s.state,
    s.outcome === null ? '' : (s.sensed ? `${s.sensed}=${s.outcome}` : s.outcome)]) {
    row.appendChild(el('span', '', text));
  }
  return row;
});

const fleetList = new VirtualList($('#fleet'), (a) => {
  const row = el('div');
  row.dataset.robot = a.robot_id; row.dataset.role = a.role;
  const doing = a.request_id ? `${a.request_id} ${a.step} ${a.action}` : '';
  for (const [text, cls] of [[a.robot_id, ''], [a.role, ''], [a.alive ? a.state : 'lost', a.alive ? 'alive' : 'dead'],
    [doing, ''], [fmtTime(a.last_heartbeat), '']]) {
    row.appendChild(el('span', cls, text));
  }
  row.title = doing;
  return row;
});
const queueList = new VirtualList($('#queues'), (robot) => el('div', '', `${robot.robot_id} queue: ` +
  robot.queue.map((x) => `${x.request_id}${x.queue_position ? ' #' + x.queue_position : ' (executing)'}`).join(', ')));

function drawFleet() {
  const f = state.fleet;
  if (!f) return;
  const active = f.servers.find((s) => s.incarnation === f.active_server);
  $('#server').textContent = active
    ? `server ${active.incarnation.slice(0, 8)} active (epoch ${active.epoch}); ${f.servers.filter((s) => s.alive).length} live`
    : 'no active server';
  fleetList.set(f.robots.flatMap((r) => r.agents));
  const queues = f.robots.filter((r) => r.queue.length);
  $('#queues').hidden = !queues.length;
  queueList.set(queues);
}

function drawRequests() {
  $('#request-count').textContent = `(${state.requests.length})`;
  requestList.set(state.requests);
}

// Which nodes of revision `rev` ran, which runs now, which edges were taken.
function highlights(rev) {
  const d = state.detail, plan = state.plans.get(rev);
  const cls = new Map();
  if (!d || !plan) return cls;
  const add = (id, c) => { if (!cls.has(id)) cls.set(id, new Set()); cls.get(id).add(c); };
  const visited = new Set();
  for (const e of d.executed) {
    if (e.revision !== rev) continue;
    visited.add(e.step_id);
    add(`r${rev}-s${e.step_id}`, e.state === 'active' ? 'kvp-current' : e.state === 'failed' ? 'kvp-failed' : 'kvp-executed');
  }
  if (d.revision === rev) {
    for (const [step, st] of d.nodes) {
      if (st === 'done') { visited.add(step); add(`r${rev}-s${step}`, 'kvp-executed'); }
      if (st === 'active') { visited.add(step); add(`r${rev}-s${step}`, 'kvp-current'); }
      if (st === 'failed') { visited.add(step); add(`r${rev}-s${step}`, 'kvp-failed'); }
      if (st === 'skipped') add(`r${rev}-s${step}`, 'kvp-skipped');
    }
    for (const step of d.active_steps) { visited.add(step); add(`r${rev}-s${step}`, 'kvp-current'); }
  }
  const taken = new Map();
  for (const b of d.branches) if (b.revision === rev) { taken.set(b.step_id, b.outcome); visited.add(b.step_id); add(`r${rev}-s${b.step_id}`, 'kvp-executed'); }
  for (const n of plan.nodes) {
    if (!visited.has(n.step_id)) continue;
    for (const e of n.edges) {
      if (!visited.has(e.to)) continue;
      if (n.kind === 'branch' && taken.has(n.step_id) && taken.get(n.step_id) !== e.outcome) continue;
      add(`r${rev}-e${n.step_id}-${e.to}`, 'kvp-taken');
    }
  }
  return cls;
}

// Toggles only the classes that changed since the last call: cheap on a 2000-step plan.
// `root`: the document, or the fragment of an SVG not yet put in.
function applyHighlights(root = document) {
  if (root === document && !document.querySelector('#svg-box svg')) return;  // none drawn (too large)
  const next = highlights(state.shownRev);
  for (const [id, set] of state.applied) {
    const e = root.getElementById(id);
    if (!e) continue;
    for (const c of set) if (!next.get(id)?.has(c)) e.classList.remove(c);
  }
  for (const [id, set] of next) {
    const e = root.getElementById(id);
    if (!e) continue;
    for (const c of set) e.classList.add(c);
  }
  state.applied = next;
  if (root === document) scrollToCurrent();
}

// Keeps the current step in view unless the user looks at another revision.
function scrollToCurrent() {
  const box = $('#svg-box'), current = box.querySelector('.kvp-current');
  if (!current || state.pinnedRev) return;
  const b = current.getBoundingClientRect(), v = box.getBoundingClientRect();
  if (b.top < v.top || b.bottom > v.bottom || b.left < v.left || b.right > v.right) {
    box.scrollTop += b.top - v.top - box.clientHeight / 2;
    box.scrollLeft += b.left - v.left - box.clientWidth / 2;
  }
}

// The plan hash the detail names for a revision ('' when not known yet).
function revisionHash(rev) {
  const r = state.detail && state.detail.revisions.find((x) => x.revision === rev);
  return r ? r.hash : '';
}

// A revision republished with other content (e.g. its robots filled in once dispatched): the
// held plan and picture are stale; the shown one is fetched and drawn again.
function invalidate(rev, hash) {
  const plan = state.plans.get(rev), svg = state.svgs.get(rev);
  if ((!plan || plan.hash === hash) && (!svg || svg.hash === hash)) return;
  state.plans.delete(rev);
  state.svgs.delete(rev);
  if (state.showing && state.showing.key === `${state.selected}\n${rev}`) state.showing = null;  // fetches the old one
  if (rev === state.shownRev) showRevision(rev);
}

// One fetch and drawing per revision at a time: the detail, a change event and a revision tab
// may all ask for it while its SVG is on the way.
function showRevision(rev) {
  const key = `${state.selected}\n${rev}`;
  if (state.showing && state.showing.key === key) return state.showing.done;
  const done = showRevisionNow(rev).finally(() => { if (state.showing && state.showing.done === done) state.showing = null; });
  state.showing = { key, done };
  return done;
}

async function showRevisionNow(rev) {
  const id = state.selected;
  if (!id || !rev) return;
  await state.healthLoaded;  // --svg-max-nodes
  const info = state.detail && state.detail.revisions.find((x) => x.revision === rev);
  if (info && info.nodes > state.svgMaxNodes) return showTooLarge(rev, info);
  // The plan (for the highlights) and its SVG in parallel; the SVG's URL names its content
  // (&h=) when the detail has said which, so the browser may keep it.
  const wantPlan = !state.plans.has(rev), wantSvg = !state.svgs.has(rev), h = revisionHash(rev);
  const [plan, svg] = await Promise.all([
    wantPlan ? getJson(`/api/plan?id=${q(id)}&rev=${rev}`).catch(() => null) : null,
    wantSvg ? fetch(`/api/svg?id=${q(id)}&rev=${rev}` + (h ? `&h=${h}` : ''))
      .then(async (r) => (r.ok ? { text: await r.text(), hash: r.headers.get('X-Plan-Hash') || '' } : Promise.reject(await r.text())))
      .catch((e) => { $('#svg-box').textContent = `no SVG for revision ${rev}: ${e}`; return null; }) : null]);
  if (id !== state.selected) return;
  if (plan) {
    state.plans.set(rev, plan);
    if (state.detail) branchList.set(state.detail.branches);  // their sensed formulas
  }
  if (svg) { state.svgs.set(rev, svg); performance.mark('kvp-svg-fetched'); }
  if (!state.plans.has(rev) || !state.svgs.has(rev)) return;
  const box = $('#svg-box'), shown = state.svgs.get(rev);
  if (state.shownRev !== rev || !box.querySelector('svg') || box.dataset.hash !== shown.hash) {
    // Parsed and highlighted off-document, then put in at once: one style and layout pass
    // for the whole plan rather than one for the SVG and another for its highlights.
    const t = document.createElement('template');
    t.innerHTML = shown.text;
    state.shownRev = rev;
    state.applied = new Map();
    applyHighlights(t.content);
    box.replaceChildren(t.content);
    box.dataset.revision = rev;
    box.dataset.hash = shown.hash;
    performance.mark('kvp-svg-inserted');
    scrollToCurrent();
  } else {
    applyHighlights();
  }
  drawRevisionTabs();
  // For the benchmark (tests/web/bench_web.py): when the first plan was on screen, highlighted,
  // and when the frame showing it had been laid out and painted.
  if (!performance.getEntriesByName('kvp-plan-shown').length) {
    performance.mark('kvp-plan-shown');
    requestAnimationFrame(() => setTimeout(() => performance.mark('kvp-plan-painted')));
  }
}

// A plan too large to draw: parsing and laying out its SVG would hold the page for seconds
// (tests/bench/README.md, "web"). The step log and the branches still follow the execution.
function showTooLarge(rev, info) {
  const box = $('#svg-box');
  if (state.shownRev !== rev || !box.querySelector('.too-large')) {
    const p = el('div', 'too-large', `Plan too large to draw here: revision ${rev}, ${info.nodes} steps ` +
      `(over kvp-web --svg-max-nodes ${state.svgMaxNodes}). The step log and the branches follow its execution. `);
    const a = el('a', '', 'Download the SVG');
    a.href = `/api/svg?id=${q(state.selected)}&rev=${rev}&force=1`;
    a.download = `${state.selected.replace(/[^A-Za-z0-9._-]/g, '_')}-r${rev}.svg`;
    p.appendChild(a);
    p.appendChild(document.createTextNode(' (Graphviz renders it first: it may take a minute).'));
    box.replaceChildren(p);
    box.dataset.revision = rev;
    box.dataset.hash = '';
    state.shownRev = rev;
    state.applied = new Map();
  }
  drawRevisionTabs();
  if (!performance.getEntriesByName('kvp-plan-shown').length) {
    performance.mark('kvp-plan-shown');
    requestAnimationFrame(() => setTimeout(() => performance.mark('kvp-plan-painted')));
  }
}

function drawRevisionTabs() {
  const d = state.detail, box = $('#revisions');
  box.replaceChildren(el('span', '', 'revisions: '));
  for (const r of d.revisions) {
    const b = el('button', r.revision === state.shownRev ? 'shown' : '', `r${r.revision}`);
    b.title = `${r.status}, ${r.nodes} nodes, planned in ${r.planning_time.toFixed(2)} s` + (r.replan_reason ? `; replanned: ${r.replan_reason}` : '');
    b.addEventListener('click', () => { state.pinnedRev = r.revision !== d.revision; showRevision(r.revision); });
    box.appendChild(b);
  }
}

function drawDetail() {
  const d = state.detail;
  $('#detail-empty').hidden = !!d;
  $('#detail').hidden = !d;
  if (!d) return;
  $('#detail-id').textContent = d.id;
  const st = $('#detail-state');
  st.textContent = d.state.toUpperCase();
  st.className = 'state state-' + d.state;
  const terminal = ['succeeded', 'failed', 'canceled', 'aborted'].includes(d.state);
  $('#cancel').hidden = !state.cancelAllowed || terminal;
  const pos = d.queue_position > 0 ? `, waiting #${d.queue_position}` : '';
  $('#detail-info').textContent = `client ${d.client_id}; robot ${d.robot_id || '-'}${pos}; revision ${d.revision}; ` +
    `${Math.round(d.progress * 100)}%; ${fmtSecs(d.duration)} s` + (d.reason ? `; ${d.reason}` : '') +
    (d.writer_lost ? '; server lost' : '');
  const running = d.executed.filter((e) => e.state === 'active');
  $('#current-step').textContent = running.length
    ? running.map((e) => `r${e.revision}:${e.step_id} ${[e.action, ...e.arguments].join(' ')}`).join('; ') : 'none';
  const sensedOf = new Map();
  for (const e of d.executed) if (e.sensed && e.outcome !== null) sensedOf.set(e.sensed, e);
  branchList.sensedOf = sensedOf;
  $('#branch-count').textContent = `(${d.branches.length})`;
  branchList.set(d.branches);
  $('#step-count').textContent = `(${d.executed.length})`;
  const atEnd = stepLog.box.scrollTop + stepLog.box.clientHeight >= stepLog.items.length * ROW - ROW;
  stepLog.set(d.executed);
  if (atEnd) stepLog.scrollTo(d.executed.length - 1);
  drawRevisionTabs();
  if (!state.pinnedRev && d.revision && d.revision !== state.shownRev) showRevision(d.revision);
  else if (state.shownRev) applyHighlights();
}

async function loadDetail() {
  const id = state.selected;
  if (!id) return;
  let d;
  try { d = await getJson(`/api/request?id=${q(id)}`); } catch (e) { return; /* not known (yet) */ }
  if (id !== state.selected) return;
  state.detail = d;
  for (const r of d.revisions) invalidate(r.revision, r.hash);
  // Drawn at once: the shown revision's plan and SVG are fetched by showRevision (from
  // drawDetail), in parallel with the plans of other revisions the branches name (for the
  // sensed formula of each branch row), which redraw the branch rows when they come.
  drawDetail();
  const want = [...new Set(d.branches.map((b) => b.revision))].filter((r) => r !== d.revision && !state.plans.has(r));
  if (!want.length) return;
  await Promise.all(want.map((r) => getJson(`/api/plan?id=${q(id)}&rev=${r}`)
    .then((plan) => { if (id === state.selected) state.plans.set(r, plan); }).catch(() => { /* not held */ })));
  if (id === state.selected && state.detail) branchList.set(state.detail.branches);
}

function select(id) {
  if (state.selected !== id) {
    state.selected = id; state.detail = null; state.plans = new Map(); state.svgs = new Map();
    state.shownRev = 0; state.pinnedRev = false; state.applied = new Map();
    $('#svg-box').replaceChildren();
    history.replaceState(null, '', '#' + encodeURIComponent(id));
  }
  requestList.set(state.requests);
  loadDetail();
}

async function loadFleet() { try { state.fleet = await getJson('/api/fleet'); drawFleet(); } catch (e) { /* retried on the next change */ } }
async function loadRequests() {
  try {
    state.requests = await getJson('/api/requests');
    drawRequests();
    if (!state.selected && state.requests.length) {
      const live = state.requests.find((r) => !['succeeded', 'failed', 'canceled', 'aborted'].includes(r.state));
      select((live || state.requests[0]).id);
    }
  } catch (e) { /* retried on the next change */ }
}

// Changes arrive as events; they are gathered for 100 ms and then fetched once each.
const pending = { fleet: false, requests: false, detail: false, timer: null };
function schedule(what) {
  pending[what] = true;
  if (pending.timer) return;
  pending.timer = setTimeout(() => {
    pending.timer = null;
    if (pending.fleet) { pending.fleet = false; loadFleet(); }
    if (pending.requests) { pending.requests = false; loadRequests(); }
    if (pending.detail) { pending.detail = false; loadDetail(); }
  }, 100);
}

function connect() {
  const es = new EventSource('/api/events');
  // Close the stream when the page goes: a browser has only 6 connections per host, and a
  // stream the page left open would hold one until the server's next write fails.
  window.addEventListener('pagehide', () => es.close());
  es.onopen = () => { $('#link').textContent = 'live'; $('#link').className = 'up'; schedule('fleet'); schedule('requests'); schedule('detail'); };
  es.onerror = () => { $('#link').textContent = 'reconnecting'; $('#link').className = 'down'; };
  es.addEventListener('change', (ev) => {
    const c = JSON.parse(ev.data);
    if (c.reset) { schedule('fleet'); schedule('requests'); schedule('detail'); return; }
    for (const x of c.changes) {
      if (x.kind === 'fleet') schedule('fleet');
      else {
        schedule('requests');
        if (x.id === state.selected) {
          if (x.kind === 'plan') invalidate(x.revision, x.hash);
          schedule('detail');
        }
      }
    }
  });
}

$('#cancel').addEventListener('click', async () => {
  if (!state.selected) return;
  const r = await fetch(`/api/cancel?id=${q(state.selected)}`, { method: 'POST' });
  if (!r.ok) alert(await r.text());
});

async function loadScene() {
  const r = await fetch('/scene.glb');
  if (!r.ok) return;
  drawTopView($('#scene'), await r.arrayBuffer());
  $('#scene').hidden = false; $('#scene-title').hidden = false;
}

// A top view of a glTF binary: every mesh's triangles projected onto the ground plane
// (glTF is y-up: x right, -z up the screen), node transforms applied (translation, rotation,
// scale, matrix).
function drawTopView(canvas, buf) {
  const dv = new DataView(buf);
  if (dv.getUint32(0, true) !== 0x46546C67) return;
  let off = 12, json = null, bin = null;
  while (off < buf.byteLength) {
    const len = dv.getUint32(off, true), type = dv.getUint32(off + 4, true);
    if (type === 0x4E4F534A) json = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, off + 8, len)));
    if (type === 0x004E4942) bin = off + 8;
    off += 8 + len;
  }
  if (!json || bin === null) return;
  const mul = (a, b) => { const o = new Array(16).fill(0); for (let i = 0; i < 4; ++i) for (let j = 0; j < 4; ++j) for (let k = 0; k < 4; ++k) o[j * 4 + i] += a[k * 4 + i] * b[j * 4 + k]; return o; };
  const local = (n) => {
    if (n.matrix) return n.matrix;
    const [x, y, z, w] = n.rotation || [0, 0, 0, 1], [sx, sy, sz] = n.scale || [1, 1, 1], t = n.translation || [0, 0, 0];
    return [(1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx, 0,
      2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy, 0,
      2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, 0, t[0], t[1], t[2], 1];
  };
  const tris = [];
  const accessor = (i) => {
    const a = json.accessors[i], v = json.bufferViews[a.bufferView];
    const start = bin + (v.byteOffset || 0) + (a.byteOffset || 0);
    const comps = { SCALAR: 1, VEC3: 3 }[a.type] || 1;
    const stride = v.byteStride || comps * ({ 5126: 4, 5125: 4, 5123: 2, 5121: 1 }[a.componentType]);
    const out = [];
    for (let k = 0; k < a.count; ++k) for (let c = 0; c < comps; ++c) {
      const p = start + k * stride + c * ({ 5126: 4, 5125: 4, 5123: 2, 5121: 1 }[a.componentType]);
      out.push(a.componentType === 5126 ? dv.getFloat32(p, true) : a.componentType === 5125 ? dv.getUint32(p, true)
        : a.componentType === 5123 ? dv.getUint16(p, true) : dv.getUint8(p));
    }
    return out;
  };
  const visit = (ni, parent) => {
    const n = json.nodes[ni], m = mul(parent, local(n));
    if (n.mesh !== undefined) for (const prim of json.meshes[n.mesh].primitives) {
      const pos = accessor(prim.attributes.POSITION);
      const idx = prim.indices !== undefined ? accessor(prim.indices) : [...Array(pos.length / 3).keys()];
      const color = prim.material !== undefined && json.materials?.[prim.material]?.pbrMetallicRoughness?.baseColorFactor;
      const pts = [];
      for (let k = 0; k < pos.length; k += 3) {
        const [x, y, z] = [pos[k], pos[k + 1], pos[k + 2]];
        pts.push([m[0] * x + m[4] * y + m[8] * z + m[12], m[2] * x + m[6] * y + m[10] * z + m[14]]);
      }
      for (let k = 0; k + 2 < idx.length; k += 3) tris.push([pts[idx[k]], pts[idx[k + 1]], pts[idx[k + 2]], color]);
    }
    for (const c of n.children || []) visit(c, m);
  };
  const id = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  for (const ni of json.scenes[json.scene || 0].nodes) visit(ni, id);
  if (!tris.length) return;
  let [x0, x1, z0, z1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const t of tris) for (const p of t.slice(0, 3)) { x0 = Math.min(x0, p[0]); x1 = Math.max(x1, p[0]); z0 = Math.min(z0, p[1]); z1 = Math.max(z1, p[1]); }
  const ctx = canvas.getContext('2d'), s = 0.9 * Math.min(canvas.width / (x1 - x0 || 1), canvas.height / (z1 - z0 || 1));
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  for (const [a, b, c, color] of tris) {
    ctx.beginPath();
    for (const [i, p] of [a, b, c].entries()) {
      const X = (p[0] - x0) * s + 0.05 * canvas.width, Y = (p[1] - z0) * s + 0.05 * canvas.height;
      if (i === 0) ctx.moveTo(X, Y); else ctx.lineTo(X, Y);
    }
    ctx.closePath();
    ctx.fillStyle = color ? `rgba(${color.slice(0, 3).map((v) => Math.round(v * 255)).join(',')},0.25)` : 'rgba(80,80,160,0.15)';
    ctx.fill();
  }
}

(async function main() {
  // Everything at once: the request named in the URL need not wait for the lists.
  state.healthLoaded = getJson('/api/health').then((h) => {
    state.cancelAllowed = h.cancel_allowed;
    if (h.svg_max_nodes) state.svgMaxNodes = h.svg_max_nodes;
    drawDetail();
  }).catch(() => { /* keep the defaults */ });
  if (location.hash.length > 1) select(decodeURIComponent(location.hash.slice(1)));
  await Promise.all([loadFleet(), loadRequests()]);
  // ?snapshot: no live stream, so that a headless browser's --virtual-time-budget ends (the
  // demo's screenshot); the page then shows the state at load time.
  if (!new URLSearchParams(location.search).has('snapshot')) connect();
  else { $('#link').textContent = 'snapshot'; $('#link').className = 'up'; }
  loadScene();
})();
