// The RSMS live view page. One WebSocket to `rsms view` (/ws) brings one JSON message per push period
// (tools/view/docs/README.md, "Messages"); this script keeps what it received in window.rsmsView, a plain
// object that tests (and anyone at the DevTools console) can read back, and draws it with dygraphs.
(function () {
  'use strict';

  const ANGLES = ['lag', 'flap', 'pitch'];
  const STATUSES = ['VALID', 'RECOVERED', 'DEGRADED', 'INVALID', 'MISSING'];
  const MAX_POINTS_PER_BLADE = 50000;  // bounded memory whatever the window and rate
  const MAX_HARMONICS_PER_BLADE = 600;
  const REDRAW_MS = 200;               // charts are redrawn at most 5 times a second
  const STALE_MS = 2000;               // no message for this long: the page says so

  const state = {
    connected: false,
    messages: 0,          // every message received (snapshot and updates)
    updates: 0,
    pointsReceived: 0,
    pointsByStatus: Object.fromEntries(STATUSES.map((s) => [s, 0])),
    harmonicsReceived: 0,
    lastSeq: null,
    lastMessageAt: null,  // Date.now() of the last message
    bus: null,            // {state, banner, writers, deadline_misses}
    banner: '',           // what the banner shows now ('' when hidden)
    session: null,
    counts: null,
    bladeInfo: [],
    health: [],
    server: null,
    decimation: null,
    blades: {},           // blade id -> {points: [...], harmonics: [...]}
    redraws: 0,
    errors: [],           // script errors caught on this page
    windowSeconds: 30,
    azimuthAngle: 'flap',
    revolutionsOverlaid: 5,
    // Delay from the view's reception of a sample (rx_ms, its UTC clock; the same clock as Date.now() on one
    // machine) to its message here and to the redraw that put its point on the page, ms (the last 10000 each).
    latency: {receivedMs: [], drawnMs: []},
    latencySummary: () => ({received: summary(state.latency.receivedMs), drawn: summary(state.latency.drawnMs)}),
  };
  window.rsmsView = state;
  window.addEventListener('error', (e) => state.errors.push(String(e.message)));

  const charts = {};  // blade id -> {strip, azimuth, harmonics, statuses}
  const MAX_LATENCIES = 10000;
  let undrawn = [];  // rx_ms of the points received since the last redraw

  function keep(list, value) {
    list.push(value);
    if (list.length > MAX_LATENCIES) list.splice(0, list.length - MAX_LATENCIES);
  }
  function summary(list) {
    if (list.length === 0) return {n: 0, p50: null, p99: null, max: null};
    const sorted = [...list].sort((a, b) => a - b);
    const at = (q) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
    return {n: sorted.length, p50: at(0.5), p99: at(0.99), max: sorted[sorted.length - 1]};
  }

  function blade(id) {
    if (!state.blades[id]) state.blades[id] = {points: [], harmonics: []};
    return state.blades[id];
  }

  function onMessage(text) {
    const m = JSON.parse(text);
    state.messages += 1;
    state.lastMessageAt = Date.now();
    state.lastSeq = m.seq;
    if (m.type === 'update') state.updates += 1;
    state.bus = m.bus;
    state.session = m.session;
    state.counts = m.counts;
    state.bladeInfo = m.blades;
    state.health = m.health;
    if (m.server) {
      state.server = m.server;
      state.decimation = {bucket_ms: m.server.bucket_ms, push_period_ms: m.server.push_period_ms};
    }
    const now = Date.now();
    for (const p of m.points) {
      if (p.rx_ms > 0) {
        keep(state.latency.receivedMs, now - p.rx_ms);
        undrawn.push(p.rx_ms);
      }
      blade(p.blade).points.push(p);
      state.pointsReceived += 1;
      state.pointsByStatus[p.status] = (state.pointsByStatus[p.status] || 0) + 1;
    }
    for (const h of m.harmonics) {
      blade(h.blade).harmonics.push(h);
      state.harmonicsReceived += 1;
    }
    trim();
    scheduleRedraw();
  }

  // Keeps each blade's points within the window (and the bound), counted from its newest point.
  function trim() {
    for (const b of Object.values(state.blades)) {
      if (b.points.length > 0) {
        const newest = b.points[b.points.length - 1].t_ns;
        const oldest = newest - state.windowSeconds * 1e9;
        let drop = 0;
        while (drop < b.points.length && b.points[drop].t_ns < oldest) drop += 1;
        drop = Math.max(drop, b.points.length - MAX_POINTS_PER_BLADE);
        if (drop > 0) b.points.splice(0, drop);
      }
      if (b.harmonics.length > MAX_HARMONICS_PER_BLADE) b.harmonics.splice(0, b.harmonics.length - MAX_HARMONICS_PER_BLADE);
    }
  }

  // A message is drawn at once unless the last redraw was less than REDRAW_MS ago: then with the next one, so
  // that a busy machine draws less often rather than falling behind.
  let redrawTimer = null;
  let lastRedraw = 0;
  function scheduleRedraw() {
    if (redrawTimer !== null) return;
    redrawTimer = setTimeout(() => {
      redrawTimer = null;
      lastRedraw = Date.now();
      redraw();
    }, Math.max(0, lastRedraw + REDRAW_MS - Date.now()));
  }

  function text(node, value) {
    node.textContent = value === null || value === undefined ? '-' : String(value);
  }
  function fixed(v, digits) {
    return v === null || v === undefined ? '-' : Number(v).toFixed(digits);
  }
  function utc(ns) {
    return ns ? new Date(ns / 1e6).toISOString().replace('T', ' ').replace('Z', '') : '-';
  }
  function row(cells, cls) {
    const tr = document.createElement('tr');
    if (cls) tr.className = cls;
    for (const c of cells) {
      const td = document.createElement('td');
      text(td, c);
      tr.appendChild(td);
    }
    return tr;
  }
  function fill(tbody, rows) {
    tbody.replaceChildren(...rows);
  }

  function drawPanels() {
    const s = state.session;
    const sessionRows = s ? [
      ['session', s.name], ['software', s.software_version + ' (' + s.source_revision + ')'],
      ['triggers per revolution', s.triggers_per_rev], ['nominal rpm', fixed(s.nominal_rpm, 1)],
      ['calibration', s.calibration.digest + ' (' + s.calibration.bytes + ' bytes)'],
      ['target', s.target.digest + ' (' + s.target.bytes + ' bytes)'],
      ['started (UTC)', utc(s.start_wall_time_ns)],
    ] : [['session', 'no SessionConfiguration received yet']];
    fill(document.querySelector('#session tbody'), sessionRows.map((r) => row(r)));
    fill(document.querySelector('#counts tbody'), state.bladeInfo.map((b) => row([
      b.blade, fixed(b.rpm, 1), b.trigger_rate_hz === null ? '-' : fixed(b.trigger_rate_hz, 1) + ' Hz',
      b.counts.VALID, b.counts.RECOVERED, b.counts.DEGRADED, b.counts.INVALID, b.counts.MISSING])));
    fill(document.querySelector('#health tbody'), state.health.map((h) =>
      row([h.component, h.unit, h.level, h.reason, utc(h.changed_wall_ns)], 'level-' + h.level)));

    let banner = state.bus && state.bus.banner ? state.bus.banner : '';
    if (!state.connected) banner = 'NO CONNECTION to rsms view (reconnecting)';
    else if (state.lastMessageAt !== null && Date.now() - state.lastMessageAt > STALE_MS) {
      banner = 'NO UPDATE from rsms view for ' + ((Date.now() - state.lastMessageAt) / 1000).toFixed(0) + ' s';
    }
    state.banner = banner;
    const node = document.getElementById('banner');
    node.hidden = banner === '';
    text(node, banner);
    if (state.decimation) {
      text(document.getElementById('decimation'), 'per ' + state.decimation.bucket_ms +
        ' ms bucket and blade, at most a min and a max point plus a gap (pushed every ' +
        state.decimation.push_period_ms + ' ms)');
    }
    if (state.server) {
      const c = state.server.clients;
      text(document.getElementById('server'), c.length + ' browser(s) connected; messages dropped for slow browsers: ' +
        state.server.messages_dropped + ' (queue bound ' + state.server.queue_bound + ')');
    }
  }

  function bladeSection(id) {
    if (charts[id]) return charts[id];
    const section = document.createElement('section');
    section.className = 'blade';
    section.id = 'blade-' + id;
    section.innerHTML = '<h2>Blade ' + id + '</h2>' +
      '<div class="charts"><div class="strip"></div><div class="azimuth"></div><div class="harmonics"></div></div>';
    document.getElementById('blades').appendChild(section);
    charts[id] = {section, strip: null, azimuth: null, harmonics: null, statuses: []};
    return charts[id];
  }

  // RECOVERED: an open ring; DEGRADED: a filled square; VALID: the line alone.
  function markPoint(statuses) {
    return function (g, series, ctx, cx, cy, color, size, idx) {
      const st = statuses[idx];
      if (st === 'RECOVERED') {
        ctx.strokeStyle = '#e69f00';
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.arc(cx, cy, 4, 0, 2 * Math.PI);
        ctx.stroke();
      } else if (st === 'DEGRADED') {
        ctx.fillStyle = '#d55e00';
        ctx.fillRect(cx - 3.5, cy - 3.5, 7, 7);
      }
    };
  }

  function stripData(b, c) {
    const newest = b.points[b.points.length - 1].t_ns;
    c.statuses.length = 0;
    const rows = [];
    for (const p of b.points) {
      rows.push([(p.t_ns - newest) / 1e9, p.lag, p.flap, p.pitch]);
      c.statuses.push(p.status);
    }
    return rows;
  }

  // The last revolutions of one angle against azimuth: one column per revolution, rows by nominal azimuth.
  function azimuthData(b) {
    const angle = state.azimuthAngle;
    const revs = [...new Set(b.points.map((p) => p.rev))].slice(-state.revolutionsOverlaid);
    const byAz = new Map();
    for (const p of b.points) {
      const col = revs.indexOf(p.rev);
      if (col < 0) continue;
      const az = Math.round(p.az * 1000) / 1000;
      if (!byAz.has(az)) byAz.set(az, new Array(revs.length).fill(null));
      byAz.get(az)[col] = p[angle];
    }
    const rows = [...byAz.keys()].sort((a, b2) => a - b2).map((az) => [az, ...byAz.get(az)]);
    return {rows, labels: ['azimuth (deg)', ...revs.map((r) => 'rev ' + r)]};
  }

  function harmonicsData(b) {
    return b.harmonics.map((h) => [h.rev, h.flap.mean, h.tpp_long, h.tpp_lat, h.lag.mean, h.pitch.mean]);
  }

  function drawBlade(id, b) {
    if (b.points.length === 0) return;
    const c = bladeSection(id);
    const strip = stripData(b, c);
    if (!c.strip) {
      c.strip = new Dygraph(c.section.querySelector('.strip'), strip, {
        labels: ['t (s)', 'lag', 'flap', 'pitch'], title: 'Angles against time (deg)', xlabel: 's before the newest sample',
        drawPoints: true, pointSize: 2, drawPointCallback: markPoint(c.statuses), connectSeparatedPoints: false,
        colors: ['#0072b2', '#009e73', '#cc79a7'], legend: 'always', animatedZooms: false,
      });
    } else {
      c.strip.updateOptions({file: strip});
    }
    const az = azimuthData(b);
    if (az.rows.length > 0) {
      if (c.azimuth) c.azimuth.destroy();  // the series (revolutions) change: a new chart is simplest
      c.azimuth = new Dygraph(c.section.querySelector('.azimuth'), az.rows, {
        labels: az.labels, title: state.azimuthAngle + ' (deg), last ' + state.revolutionsOverlaid + ' revolutions',
          xlabel: 'azimuth (deg)', drawPoints: true, pointSize: 2, valueRange: null,
        dateWindow: [0, 360], legend: 'never',
      });
    }
    if (b.harmonics.length > 0) {
      const h = harmonicsData(b);
      if (!c.harmonics) {
        c.harmonics = new Dygraph(c.section.querySelector('.harmonics'), h, {
          labels: ['revolution', 'flap mean', 'TPP long (b1c)', 'TPP lat (b1s)', 'lag mean', 'pitch mean'],
          title: 'Per revolution (deg)', xlabel: 'revolution', legend: 'always', labelsSeparateLines: false,
          drawPoints: true, pointSize: 1.5,
        });
      } else {
        c.harmonics.updateOptions({file: h});
      }
    }
  }

  function redraw() {
    drawPanels();
    for (const [id, b] of Object.entries(state.blades)) drawBlade(id, b);
    state.redraws += 1;
    const drawn = Date.now();  // dygraphs draws synchronously: the points are on the canvas now
    for (const rx of undrawn) keep(state.latency.drawnMs, drawn - rx);
    undrawn = [];
  }

  function connect() {
    const ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
    ws.onopen = () => {
      state.connected = true;
      text(document.getElementById('connection'), 'connected');
    };
    ws.onmessage = (e) => onMessage(e.data);
    ws.onclose = () => {
      state.connected = false;
      text(document.getElementById('connection'), 'disconnected');
      drawPanels();
      setTimeout(connect, 1000);
    };
  }

  window.addEventListener('DOMContentLoaded', () => {
    const bind = (id, key, parse) => document.getElementById(id).addEventListener('change', (e) => {
      state[key] = parse(e.target.value);
      redraw();
    });
    bind('window-seconds', 'windowSeconds', Number);
    bind('azimuth-angle', 'azimuthAngle', String);
    bind('revolutions', 'revolutionsOverlaid', Number);
    setInterval(drawPanels, 1000);  // the stale-data banner appears even when nothing arrives
    connect();
  });
})();
