// AMAN timeline (ladder) page: one vertical time axis per runway in use, the flights' ETAs on
// its left and their STAs on its right, now at the bottom and the future upwards; a plan view of
// the paths and the flights' latest positions; the landing sequence as a table.
//
// Plain browser JavaScript, no library and no build step. It reads only this service's API:
// it polls GET /v1/airports/{icao}/schedule every POLL_MS and redraws when the version changes
// (a surveillance batch or a planner's change stores a new version).
"use strict";

(() => {
  const POLL_MS = 2000;
  const POSITIONS_MS = 5000;
  // Within this of the wall clock the schedule is live (now = wall clock); further off it is a
  // replay or a demo (now = the time the schedule was computed at).
  const LIVE_SKEW_S = 600;
  const MIN_SPAN_S = 45 * 60;
  const MAX_SPAN_S = 120 * 60;
  const SVG_NS = "http://www.w3.org/2000/svg";

  const parts = location.pathname.split("/").filter(Boolean);
  const ICAO = decodeURIComponent(parts[parts.length - 1] || "").toUpperCase();
  const API = new URL("../v1/", location.href);

  const state = {
    airport: null,
    schedule: null,
    flights: {},
    positions: [],
    paths: null,
    libraryId: undefined,
    lastOk: 0,
    positionsAt: 0,
    error: null,
    highlight: null,
  };

  // ------------------------------------------------------------------ helpers

  class ApiError extends Error {
    constructor(status, detail) {
      super(detail);
      this.status = status;
    }
  }

  async function getJSON(path) {
    const r = await fetch(new URL(path, API), {
      cache: "no-store",
      headers: { Accept: "application/json" },
    });
    if (!r.ok) {
      let detail = r.statusText;
      try {
        const body = await r.json();
        detail = body.detail || body.title || detail;
      } catch (_) {
        // not JSON: keep the status text
      }
      throw new ApiError(r.status, detail);
    }
    return r.json();
  }

  const t = (iso) => Date.parse(iso) / 1000;
  const pad = (n) => String(n).padStart(2, "0");

  function hms(s) {
    const d = new Date(s * 1000);
    return `${pad(d.getUTCHours())}:${pad(d.getUTCMinutes())}:${pad(d.getUTCSeconds())}`;
  }

  function hm(s) {
    const d = new Date(s * 1000);
    return `${pad(d.getUTCHours())}:${pad(d.getUTCMinutes())}`;
  }

  function dur(s) {
    const a = Math.round(Math.abs(s));
    return `${Math.floor(a / 60)}:${pad(a % 60)}`;
  }

  function signedDur(s) {
    if (Math.abs(s) < 0.5) return "0:00";
    return (s < 0 ? "\u2212" : "+") + dur(s);
  }

  // The absorption of an entry as short advice: speed, path stretch, holding (m:ss each).
  function advice(e) {
    const a = e.absorption || { speed_s: 0, path_stretch_s: 0, holding_s: 0 };
    const out = [];
    if (a.holding_s >= 1) out.push(`HOLD ${dur(a.holding_s)}`);
    if (a.path_stretch_s >= 1) out.push(`PS ${dur(a.path_stretch_s)}`);
    if (Math.abs(a.speed_s) >= 1) out.push(`SPD ${a.speed_s < 0 ? "\u2212" : ""}${dur(a.speed_s)}`);
    return out.length ? out.join(" ") : "\u2014";
  }

  function delayClass(e) {
    const a = e.absorption || {};
    if (a.holding_s >= 1 || e.delay_s > 300) return "d-bad";
    if (e.delay_s < -0.5) return "d-neg";
    if (e.delay_s > 60) return "d-warn";
    return "d-ok";
  }

  function el(name, attrs = {}, text) {
    const node = document.createElementNS(SVG_NS, name);
    for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
    if (text !== undefined) node.textContent = text;
    return node;
  }

  function clear(node) {
    while (node.firstChild) node.removeChild(node.firstChild);
  }

  // Label positions on one side of an axis: as near their marks as they can be without
  // overlapping, `h` apart, inside [top, bottom] (marks sorted bottom to top in the input).
  function spread(ys, h, top, bottom) {
    const out = ys.slice();
    for (let i = 0; i < out.length; i++) {
      out[i] = Math.min(out[i], bottom);
      if (i > 0) out[i] = Math.min(out[i], out[i - 1] - h);
    }
    // pushed past the top: push back down from the top
    for (let i = out.length - 1; i >= 0; i--) {
      const limit = i === out.length - 1 ? top : out[i + 1] + h;
      if (out[i] < limit) out[i] = limit;
    }
    return out;
  }

  // ------------------------------------------------------------------ the clock of the view

  // Now [POSIX s] and whether the schedule is live or replayed.
  function viewNow() {
    const wall = Date.now() / 1000;
    if (!state.schedule) return { now: wall, live: true };
    const gen = t(state.schedule.generated_at);
    if (Math.abs(wall - gen) <= LIVE_SKEW_S) return { now: wall, live: true };
    return { now: gen, live: false };
  }

  // ------------------------------------------------------------------ data

  async function refreshAll(schedule) {
    const [airport, flights, positions] = await Promise.all([
      getJSON(`airports/${ICAO}`),
      getJSON(`flights?airport_icao=${encodeURIComponent(ICAO)}`),
      getJSON(`airports/${ICAO}/positions`),
    ]);
    if (airport.path_library_id !== state.libraryId) {
      state.paths = airport.path_library_id
        ? await getJSON(`path-libraries/${encodeURIComponent(airport.path_library_id)}/paths.geojson`)
        : null;
      state.libraryId = airport.path_library_id;
    }
    state.airport = airport;
    state.flights = Object.fromEntries(flights.items.map((f) => [f.callsign, f]));
    state.positions = positions.items;
    state.positionsAt = Date.now();
    state.schedule = schedule;
  }

  async function poll() {
    try {
      const schedule = await getJSON(`airports/${ICAO}/schedule`);
      const old = state.schedule;
      if (!old || old.version !== schedule.version || old.generated_at !== schedule.generated_at) {
        await refreshAll(schedule);
        renderAll();
      } else if (Date.now() - state.positionsAt > POSITIONS_MS) {
        state.positions = (await getJSON(`airports/${ICAO}/positions`)).items;
        state.positionsAt = Date.now();
        renderPlan();
      }
      state.lastOk = Date.now();
      state.error = null;
    } catch (err) {
      state.error = err;
    }
    renderHeader();
    setTimeout(poll, POLL_MS);
  }

  // ------------------------------------------------------------------ header

  function runwaysInUse() {
    const a = state.airport;
    if (!a) return [];
    const configured = a.runways.map((r) => r.id);
    const inUse = a.runways_in_use || a.active_runways;
    if (Array.isArray(inUse) && inUse.length) {
      return inUse.map((r) => (typeof r === "string" ? r : r.id)).filter((r) => r);
    }
    const used = new Set((state.schedule ? state.schedule.sequence : []).map((e) => e.runway));
    const list = configured.filter((r) => used.has(r));
    for (const r of used) if (!list.includes(r)) list.push(r);
    return list.length ? list : configured.slice(0, 1);
  }

  function renderHeader() {
    document.getElementById("airport").textContent = ICAO;
    document.title = `AMAN timeline ${ICAO}`;
    const { now, live } = viewNow();
    document.getElementById("clock").textContent = hms(Date.now() / 1000) + "Z";
    const status = document.getElementById("status");
    const notice = document.getElementById("notice");
    const s = state.schedule;
    if (s) {
      document.getElementById("now-kind").textContent = live ? "NOW" : "REPLAY TIME";
      document.getElementById("now").textContent = hms(now) + "Z";
      document.getElementById("freeze").textContent = `${Math.round(s.freeze_horizon_s / 60)} min`;
      document.getElementById("version").textContent = String(s.version);
      document.getElementById("count").textContent = String(s.sequence.length);
      document.getElementById("runways").textContent = runwaysInUse().join(" ") || "--";
    }
    const staleFor = (Date.now() - state.lastOk) / 1000;
    let message = "";
    if (state.error) {
      const e = state.error;
      message =
        e.status === 404
          ? `${ICAO}: ${e.message}`
          : `no answer from the AMAN service (${e.message}); showing the last schedule`;
    }
    if (state.error && (!s || staleFor > 3 * (POLL_MS / 1000))) {
      status.textContent = s ? `STALE ${Math.round(staleFor)} s` : "NO DATA";
      status.className = "status stale";
    } else if (s) {
      status.textContent = live ? "LIVE" : "REPLAY";
      status.className = live ? "status live" : "status replay";
    }
    if (!message && s && !inView(s)) {
      message =
        `the schedule was computed at ${new Date(t(s.generated_at) * 1000).toISOString()}, ` +
        "away from its flights: the now and freeze lines are outside the view";
    }
    notice.hidden = !message;
    notice.textContent = message;
  }

  // ------------------------------------------------------------------ the ladders

  // The time span of the ladders [t0, t1] (t0 at the bottom) and whether now is in it.
  function timeSpan(sequence, now) {
    const times = sequence.flatMap((e) => [t(e.eta_runway), t(e.sta_runway)]);
    const near = times.filter((x) => x >= now - 600 && x <= now + MAX_SPAN_S);
    if (!times.length || near.length) {
      const last = near.length ? Math.max(...near) : now;
      const t1 = Math.max(now + MIN_SPAN_S, Math.min(last + 180, now + MAX_SPAN_S));
      return { t0: now - 180, t1, nowInView: true };
    }
    // the flights are far from the schedule's clock (a demo computed on another day): show them
    const lo = Math.min(...times) - 180;
    const hi = Math.max(Math.max(...times) + 180, lo + 25 * 60);
    return { t0: lo, t1: hi, nowInView: false };
  }

  function inView(s) {
    return timeSpan(s.sequence, viewNow().now).nowInView;
  }

  function renderLadders() {
    const host = document.getElementById("ladders");
    const runways = runwaysInUse();
    const wanted = runways.map((r) => `ladder-${r}`);
    for (const child of Array.from(host.children)) {
      if (!wanted.includes(child.id)) host.removeChild(child);
    }
    for (const rwy of runways) {
      let box = document.getElementById(`ladder-${rwy}`);
      if (!box) {
        box = document.createElement("div");
        box.className = "ladder";
        box.id = `ladder-${rwy}`;
        box.dataset.runway = rwy;
        box.appendChild(el("svg"));
        host.appendChild(box);
      }
      drawLadder(box.firstChild, rwy);
    }
  }

  function drawLadder(svg, rwy) {
    const W = svg.clientWidth || 800;
    const H = svg.clientHeight || 900;
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    clear(svg);
    const s = state.schedule;
    const { now } = viewNow();
    const all = s.sequence.filter((e) => e.runway === rwy);
    const span = timeSpan(s.sequence, now);
    const top = 58;
    const bottom = H - 22;
    const y = (x) => bottom - ((x - span.t0) / (span.t1 - span.t0)) * (bottom - top);
    const axisW = 64;
    const axisX = Math.round(W * 0.4);
    const axL = axisX - axisW / 2;
    const axR = axisX + axisW / 2;

    svg.appendChild(el("text", { x: 12, y: 22, class: "title" }, `RWY ${rwy}`));
    svg.appendChild(
      el("text", { x: W - 12, y: 22, class: "dim", "text-anchor": "end", "font-size": 12 },
        `${all.length} arrivals · threshold times`),
    );
    svg.appendChild(el("text", { x: axL - 10, y: 46, class: "axis-head", "text-anchor": "end" }, "ETA"));
    svg.appendChild(el("text", { x: axR + 10, y: 46, class: "axis-head" }, "STA"));

    // frozen band and freeze line
    const freezeT = now + s.freeze_horizon_s;
    if (span.nowInView) {
      const yf = Math.max(top, y(freezeT));
      svg.appendChild(el("rect", { x: 0, y: yf, width: W, height: Math.max(0, y(now) - yf), class: "frozen-band" }));
    }

    // the time axis: a tick every minute, a time every 5 minutes
    svg.appendChild(el("rect", { x: axL, y: top, width: axisW, height: bottom - top, fill: "#0a1220" }));
    svg.appendChild(el("line", { x1: axL, y1: top, x2: axL, y2: bottom, class: "tick" }));
    svg.appendChild(el("line", { x1: axR, y1: top, x2: axR, y2: bottom, class: "tick" }));
    const minutes = (span.t1 - span.t0) / 60;
    const axisLabels = [];
    const labelEvery = minutes > 100 ? 10 : 5;
    for (let m = Math.ceil(span.t0 / 60); m * 60 <= span.t1; m++) {
      const yy = y(m * 60);
      const major = m % labelEvery === 0;
      svg.appendChild(el("line", { x1: axL, y1: yy, x2: axL + (major ? 12 : 6), y2: yy, class: major ? "tick" : "tick minor" }));
      svg.appendChild(el("line", { x1: axR - (major ? 12 : 6), y1: yy, x2: axR, y2: yy, class: major ? "tick" : "tick minor" }));
      if (major) {
        svg.appendChild(el("line", { x1: 0, y1: yy, x2: axL, y2: yy, class: "grid", "stroke-opacity": 0.5 }));
        svg.appendChild(el("line", { x1: axR, y1: yy, x2: W, y2: yy, class: "grid", "stroke-opacity": 0.5 }));
        // on top of the ETA-STA links (drawn after them), on the axis' own background
        axisLabels.push([yy, hm(m * 60)]);
      }
    }

    if (span.nowInView) {
      const yn = y(now);
      svg.appendChild(el("line", { x1: 0, y1: yn, x2: W, y2: yn, class: "now-line" }));
      svg.appendChild(el("text", { x: 8, y: yn - 5, class: "now-label" }, `NOW ${hms(now)}`));
      if (freezeT <= span.t1) {
        const yf = y(freezeT);
        svg.appendChild(el("line", { x1: 0, y1: yf, x2: W, y2: yf, class: "freeze-line" }));
        svg.appendChild(el("text", { x: 8, y: yf - 5, class: "freeze-label" }, `FREEZE ${hm(freezeT)}`));
      }
    }

    // flights: marks at their times, labels spread so none overlaps
    const shown = all.filter((e) => t(e.sta_runway) <= span.t1 && t(e.sta_runway) >= span.t0);
    const later = all.filter((e) => t(e.sta_runway) > span.t1).length;
    const LH = 19;
    const byEta = shown.slice().sort((a, b) => t(a.eta_runway) - t(b.eta_runway));
    const bySta = shown.slice().sort((a, b) => t(a.sta_runway) - t(b.sta_runway) || a.position - b.position);
    const clampY = (v) => Math.min(bottom, Math.max(top, v));
    const etaY = spread(byEta.map((e) => clampY(y(t(e.eta_runway)))), LH, top + 8, bottom);
    const staY = spread(bySta.map((e) => clampY(y(t(e.sta_runway)))), LH, top + 8, bottom);
    const etaAt = new Map(byEta.map((e, i) => [e.callsign, etaY[i]]));
    const staAt = new Map(bySta.map((e, i) => [e.callsign, staY[i]]));

    const links = el("g");
    const etaLayer = el("g");
    const staLayer = el("g");
    svg.append(links, etaLayer, staLayer);
    const axisLayer = el("g");
    svg.appendChild(axisLayer);
    for (const [yy, text] of axisLabels) {
      axisLayer.appendChild(el("rect", { x: axisX - 22, y: yy - 9, width: 44, height: 16, fill: "#0a1220" }));
      axisLayer.appendChild(el("text", { x: axisX, y: yy + 4, class: "axis-time", "text-anchor": "middle" }, text));
    }
    const labelL = axL - 34;
    const labelR = axR + 34;
    for (const e of shown) {
      const f = state.flights[e.callsign] || {};
      const wake = f.wake_category || "?";
      const ye = clampY(y(t(e.eta_runway)));
      const ys = clampY(y(t(e.sta_runway)));
      const cls = e.frozen ? "flight frozen" : "flight";
      const hl = state.highlight === e.callsign ? " hl" : "";
      const colour = e.frozen ? "var(--frozen)" : "var(--sta)";

      links.appendChild(el("line", { x1: axL, y1: ye, x2: axR, y2: ys, class: "link", stroke: colour, "stroke-opacity": 0.8 }));

      // ETA side
      const ge = el("g", { class: cls + hl, "data-callsign": e.callsign, "data-eta": e.eta_runway, "data-y": ye.toFixed(1) });
      const yl = etaAt.get(e.callsign);
      ge.appendChild(el("path", { d: `M${axL} ${ye} l-9 -5 v10 z`, class: "eta-mark" }));
      ge.appendChild(el("polyline", { points: `${axL - 10},${ye} ${labelL + 6},${yl} ${labelL},${yl}`, class: "leader" }));
      const bgE = el("rect", { x: labelL - 232, y: yl - 13, width: 232, height: 17, rx: 2, class: "label-bg" });
      ge.appendChild(bgE);
      const te = el("text", { x: labelL - 4, y: yl, class: "eta-label", "text-anchor": "end" });
      te.appendChild(el("tspan", { class: "cs", "font-weight": 700 }, e.callsign));
      te.appendChild(el("tspan", { dx: 8 }, `${f.aircraft_type || ""} ${wake}`));
      te.appendChild(el("tspan", { dx: 10, class: "dim" }, hms(t(e.eta_runway))));
      ge.appendChild(te);
      etaLayer.appendChild(ge);
      const wE = Math.ceil(te.getBBox().width) + 12;
      bgE.setAttribute("x", String(labelL + 2 - wE));
      bgE.setAttribute("width", String(wE));

      // STA side
      const gs = el("g", {
        class: cls + hl,
        "data-callsign": e.callsign,
        "data-sta": e.sta_runway,
        "data-frozen": String(e.frozen),
        "data-y": ys.toFixed(1),
      });
      const yr = staAt.get(e.callsign);
      gs.appendChild(el("path", { d: `M${axR} ${ys} l9 -5 v10 z`, class: "sta-mark" }));
      gs.appendChild(el("polyline", { points: `${axR + 10},${ys} ${labelR - 6},${yr} ${labelR},${yr}`, class: "leader" }));
      const bgS = el("rect", { x: labelR - 2, y: yr - 13, width: 200, height: 17, rx: 2, class: "label-bg" });
      gs.appendChild(bgS);
      const ts = el("text", { x: labelR + 2, y: yr, class: "sta-label" });
      ts.appendChild(el("tspan", { class: "dim" }, hms(t(e.sta_runway))));
      ts.appendChild(el("tspan", { dx: 10, class: "seq-no" }, String(e.position + 1).padStart(2, " ")));
      ts.appendChild(el("tspan", { dx: 8, class: "cs" }, e.callsign));
      ts.appendChild(el("tspan", { dx: 8 }, wake));
      ts.appendChild(el("tspan", { dx: 12, class: delayClass(e) }, signedDur(e.delay_s)));
      ts.appendChild(el("tspan", { dx: 10, class: "dim" }, advice(e)));
      if (e.frozen) ts.appendChild(el("tspan", { dx: 10, class: "freeze-label" }, "FRZ"));
      gs.appendChild(ts);
      staLayer.appendChild(gs);
      bgS.setAttribute("width", String(Math.ceil(ts.getBBox().width) + 10));
      for (const g of [ge, gs]) {
        g.addEventListener("mouseenter", () => setHighlight(e.callsign));
        g.addEventListener("mouseleave", () => setHighlight(null));
      }
    }
    if (later) {
      svg.appendChild(el("text", { x: axR + 10, y: top - 2, class: "more" }, `\u25B2 ${later} later`));
    }
  }

  // ------------------------------------------------------------------ the plan view

  // The label row nearest `y` (upwards first, then downwards) where a w x h label at `x`
  // overlaps none of `placed`.
  function freeSpot(placed, x, y, w, h) {
    const clear = (yy) => placed.every((o) => Math.abs(o.x - x) >= w || Math.abs(o.y - yy) >= h);
    for (let k = 0; k < 40; k++) {
      for (const yy of [y - k * 7, y + k * 7]) if (clear(yy)) return yy;
    }
    return y;
  }

  function project(ref) {
    const k = Math.cos((ref[1] * Math.PI) / 180);
    // local equirectangular projection [NM east, NM north]: enough for a TMA drawing
    return (lon, lat) => [(lon - ref[0]) * 60 * k, (lat - ref[1]) * 60];
  }

  function renderPlan() {
    const svg = document.getElementById("plan");
    const a = state.airport;
    if (!a) return;
    const W = svg.clientWidth || 700;
    const H = svg.clientHeight || 500;
    svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
    clear(svg);
    const runways = runwaysInUse();
    const rwyCfg = a.runways.filter((r) => runways.includes(r.id));
    const ref0 = rwyCfg[0] || a.runways[0];
    const ref = [ref0.threshold_lon_deg, ref0.threshold_lat_deg];
    const p = project(ref);
    const features = state.paths ? state.paths.features : [];
    const pathsUsed = new Set(
      state.schedule.sequence.map((e) => e.eta_window && e.eta_window.path_id).filter((x) => x),
    );
    const pts = [[0, 0]];
    for (const f of features) for (const c of f.geometry.coordinates) pts.push(p(c[0], c[1]));
    for (const fx of a.feeder_fixes) pts.push(p(fx.lon_deg, fx.lat_deg));
    for (const pos of state.positions) pts.push(p(pos.lon_deg, pos.lat_deg));
    const xs = pts.map((q) => q[0]);
    const ys = pts.map((q) => q[1]);
    const pad = 44;
    const labels = []; // placed text boxes {x, y}, so flight labels avoid the others
    const minX = Math.min(...xs) - 3, maxX = Math.max(...xs) + 3;
    const minY = Math.min(...ys) - 3, maxY = Math.max(...ys) + 3;
    const scale = Math.min((W - 2 * pad) / (maxX - minX), (H - 2 * pad) / (maxY - minY));
    const cx = (minX + maxX) / 2, cy = (minY + maxY) / 2;
    const X = (q) => W / 2 + (q[0] - cx) * scale;
    const Y = (q) => H / 2 - (q[1] - cy) * scale;
    document.getElementById("plan-sub").textContent =
      `${state.libraryId ? "paths of " + state.libraryId : "no path library"} · latest positions`;

    // range rings around the threshold every 10 NM
    const o = [X([0, 0]), Y([0, 0])];
    const farthest = Math.max(...pts.map((q) => Math.hypot(q[0], q[1])));
    for (let r = 10; r <= farthest + 10; r += 10) {
      svg.appendChild(el("circle", { cx: o[0], cy: o[1], r: r * scale, class: "ring" }));
      svg.appendChild(el("text", { x: o[0] + 3, y: o[1] - r * scale - 3, class: "ring-label" }, `${r} NM`));
    }

    // paths
    for (const f of features) {
      const c = f.geometry.coordinates.map((q) => p(q[0], q[1]));
      const id = (f.properties && (f.properties.path_id || f.properties.id)) || f.id || "";
      const active = pathsUsed.has(id) ? " active" : "";
      svg.appendChild(el("polyline", { points: c.map((q) => `${X(q)},${Y(q)}`).join(" "), class: "path" + active, "data-path": id }));
      if (c.length) {
        svg.appendChild(el("text", { x: X(c[0]) - 8, y: Y(c[0]) + 14, class: "path-label", "text-anchor": "end" }, id));
      }
    }

    // runways in use: threshold, a runway symbol, the extended centreline to the gate
    for (const r of rwyCfg) {
      const th = p(r.threshold_lon_deg, r.threshold_lat_deg);
      const h = (r.heading_deg * Math.PI) / 180;
      const len = 1.8; // NM, a symbol (the configuration does not carry the runway's length)
      const end = [th[0] + len * Math.sin(h), th[1] + len * Math.cos(h)];
      const gd = r.gate_distance_nm || 10;
      const gate = [th[0] - gd * Math.sin(h), th[1] - gd * Math.cos(h)];
      svg.appendChild(el("line", { x1: X(gate), y1: Y(gate), x2: X(th), y2: Y(th), class: "centreline" }));
      svg.appendChild(el("line", { x1: X(th), y1: Y(th), x2: X(end), y2: Y(end), class: "runway" }));
      svg.appendChild(el("path", { d: `M${X(gate) - 5} ${Y(gate)} h10 M${X(gate)} ${Y(gate) - 5} v10`, class: "fix" }));
      svg.appendChild(el("text", { x: X(gate) + 7, y: Y(gate) + 4, class: "fix-label" }, `GATE ${gd} NM`));
      svg.appendChild(el("text", { x: X(end) + 8, y: Y(end), class: "title", "font-size": 13 }, r.id));
    }
    for (const fx of a.feeder_fixes) {
      const q = p(fx.lon_deg, fx.lat_deg);
      svg.appendChild(el("path", { d: `M${X(q)} ${Y(q) - 6} l5 9 h-10 z`, class: "fix" }));
      svg.appendChild(el("text", { x: X(q) - 8, y: Y(q) + 2, class: "fix-label", "text-anchor": "end" }, fx.name));
    }

    // flights at their latest known positions
    const entries = new Map(state.schedule.sequence.map((e) => [e.callsign, e]));
    for (const pos of state.positions) {
      const e = entries.get(pos.callsign);
      const q = p(pos.lon_deg, pos.lat_deg);
      const frozen = e && e.frozen ? " frozen" : "";
      const g = el("g", { class: "ac-pos" + (state.highlight === pos.callsign ? " hl" : ""), "data-callsign": pos.callsign });
      g.appendChild(el("rect", { x: X(q) - 4, y: Y(q) - 4, width: 8, height: 8, class: "ac" + frozen }));
      if (pos.track_deg !== null && pos.track_deg !== undefined && pos.groundspeed_kt) {
        const tr = (pos.track_deg * Math.PI) / 180;
        const lead = (pos.groundspeed_kt / 60) * 2; // NM flown in 2 minutes
        g.appendChild(el("line", {
          x1: X(q), y1: Y(q), x2: X(q) + lead * scale * Math.sin(tr), y2: Y(q) - lead * scale * Math.cos(tr),
          class: "leader",
        }));
      }
      // label: callsign, then sequence number and altitude/source
      const lx = X(q) + 8;
      const ly = freeSpot(labels, lx, Y(q) - 8, 86, 27);
      labels.push({ x: lx, y: ly });
      if (Math.abs(ly - (Y(q) - 8)) > 2) {
        g.appendChild(el("line", { x1: X(q), y1: Y(q), x2: lx - 2, y2: ly + 2, class: "leader" }));
      }
      g.appendChild(el("text", { x: lx, y: ly, class: "ac-label" + frozen }, pos.callsign));
      const alt = pos.altitude_ft !== null && pos.altitude_ft !== undefined
        ? `A${String(Math.round(pos.altitude_ft / 100)).padStart(3, "0")}`
        : hm(t(pos.time));
      const seq = e ? `#${e.position + 1} ${e.runway}` : "";
      g.appendChild(el("text", { x: lx, y: ly + 12, class: "ac-sub" }, `${seq} ${alt}`.trim()));
      g.addEventListener("mouseenter", () => setHighlight(pos.callsign));
      g.addEventListener("mouseleave", () => setHighlight(null));
      svg.appendChild(g);
    }

    // scale bar and north arrow
    const bar = 10 * scale;
    svg.appendChild(el("line", { x1: 14, y1: H - 14, x2: 14 + bar, y2: H - 14, class: "scale" }));
    svg.appendChild(el("text", { x: 14, y: H - 20, class: "ring-label" }, "10 NM"));
    svg.appendChild(el("path", { d: `M${W - 20} 14 l6 16 l-6 -5 l-6 5 z`, fill: "#8aa0bf" }));
    svg.appendChild(el("text", { x: W - 20, y: 44, class: "ring-label", "text-anchor": "middle" }, "N"));
  }

  // ------------------------------------------------------------------ the sequence table

  function renderTable() {
    const body = document.querySelector("#sequence tbody");
    clear(body);
    const order = runwaysInUse();
    const rank = (r) => (order.includes(r) ? order.indexOf(r) : order.length);
    const rows = state.schedule.sequence
      .slice()
      .sort((a, b) => t(a.sta_runway) - t(b.sta_runway) || rank(a.runway) - rank(b.runway));
    for (const e of rows) {
      const f = state.flights[e.callsign] || {};
      const tr = document.createElement("tr");
      tr.dataset.callsign = e.callsign;
      tr.dataset.sta = e.sta_runway;
      tr.dataset.frozen = String(e.frozen);
      if (e.frozen) tr.classList.add("frozen");
      if (state.highlight === e.callsign) tr.classList.add("hl");
      const cells = [
        [String(e.position + 1), "num"],
        [e.callsign, "cs"],
        [f.aircraft_type || "", ""],
        [f.wake_category || "", ""],
        [e.runway, ""],
        [hms(t(e.eta_runway)), "eta"],
        [hms(t(e.sta_runway)), "sta"],
        [signedDur(e.delay_s), "num " + delayClass(e)],
        [advice(e), ""],
      ];
      for (const [text, cls] of cells) {
        const td = document.createElement("td");
        td.textContent = text;
        if (cls) td.className = cls;
        tr.appendChild(td);
      }
      const last = document.createElement("td");
      if (e.frozen) {
        const tag = document.createElement("span");
        tag.className = "tag";
        tag.textContent = "FROZEN";
        last.appendChild(tag);
      }
      tr.appendChild(last);
      tr.addEventListener("mouseenter", () => setHighlight(e.callsign));
      tr.addEventListener("mouseleave", () => setHighlight(null));
      body.appendChild(tr);
    }
  }

  // ------------------------------------------------------------------ drawing

  function setHighlight(callsign) {
    if (state.highlight === callsign) return;
    state.highlight = callsign;
    for (const node of document.querySelectorAll("[data-callsign]")) {
      node.classList.toggle("hl", node.dataset.callsign === callsign);
    }
  }

  function renderAll() {
    if (!state.schedule || !state.airport) return;
    renderHeader();
    renderLadders();
    renderPlan();
    renderTable();
    document.body.dataset.version = String(state.schedule.version);
  }

  let resizeTimer = null;
  window.addEventListener("resize", () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(renderAll, 100);
  });
  // live: now and the freeze line move with the wall clock
  setInterval(() => {
    renderHeader();
    if (state.schedule && state.airport && viewNow().live) renderLadders();
  }, 1000);
  poll();
})();
