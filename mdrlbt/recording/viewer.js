// mdrlbt view: the page's script. It reads the recording written into the page (JSON in
// #recording), lays the tree out once, and redraws the tree colours, the arena and the panel
// for the current decision. A node's status in decision k is the last one it took in that
// decision's ticks other than a reset to IDLE (so a node that finished shows how), else the
// one it kept (EpisodeRecord.statuses_at says the same); they are computed once per
// episode as one table (decisions x nodes).
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("recording").textContent);
  const SVG = "http://www.w3.org/2000/svg";
  const STATUS = data.statusNames;
  const COLOURS = ["#c8ccd2", "#f0a030", "#3cb44b", "#e6194b", "#8ecae6"];
  const nodes = data.nodes; // by uid - 1
  const nodeCount = nodes.length;
  const children = nodes.map(() => []);
  nodes.forEach((n) => { if (n.parent > 0) children[n.parent - 1].push(n.uid); });
  const brains = {};
  data.brains.forEach((b) => { brains[b.name] = b; });
  const ui = (id) => document.getElementById(id);
  const state = { episode: 0, decision: 0, playing: false, selected: 0, zoom: 0, clock: 0 };
  const cache = {};

  // ---- per-episode tables ---------------------------------------------------------------
  function tables(index) {
    if (cache[index]) return cache[index];
    const ep = data.episodes[index];
    const rows = ep.times.length;
    const width = nodeCount + 1;
    const statuses = new Uint8Array(rows * width);
    let t = 0;
    const current = new Uint8Array(width);
    const touched = new Int32Array(width).fill(-1);
    for (let d = 0; d < rows; d++) {
      const row = statuses.subarray(d * width, (d + 1) * width);
      row.set(current);
      while (t < ep.trDecision.length && ep.trDecision[t] <= d) {
        const uid = ep.trUid[t], status = ep.trStatus[t];
        if (touched[uid] !== d) { touched[uid] = d; row[uid] = 0; }
        if (status !== 0) row[uid] = status;
        current[uid] = status;
        t++;
      }
    }
    // answers of each node, in decision order: {brain, rows: [answer indices]}
    const answersOf = {};
    for (const [brain, a] of Object.entries(ep.answers)) {
      a.decision.forEach((d, i) => {
        const key = a.uid[i];
        (answersOf[key] = answersOf[key] || { brain: brain, rows: [] }).rows.push(i);
      });
    }
    // rewards of each node: cumulative sums by term after each of its rows
    const rewardsOf = {};
    ep.rwUid.forEach((uid, i) => {
      const entry = (rewardsOf[uid] = rewardsOf[uid] || { decisions: [], sums: [] });
      const last = entry.sums.length ? entry.sums[entry.sums.length - 1] : data.rewardTerms.map(() => 0);
      entry.decisions.push(ep.rwDecision[i]);
      entry.sums.push(last.map((v, k) => v + (ep.rwTerms[i][k] || 0)));
    });
    // events so far, per decision
    const eventSums = [];
    let running = data.events.map(() => 0);
    for (let d = 0; d < rows; d++) {
      running = running.map((v, k) => v + ((ep.events[d] || [])[k] || 0));
      eventSums.push(running);
    }
    cache[index] = { ep, rows, width, statuses, answersOf, rewardsOf, eventSums };
    return cache[index];
  }

  // last index i of sorted ``values`` (through ``at``) with value <= x, or -1
  function lastAtOrBefore(count, at, x) {
    let lo = 0, hi = count - 1, found = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (at(mid) <= x) { found = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return found;
  }

  // ---- tree layout (top-down: leaves in order, parents centred over their children) -----
  const BOX_W = 122, BOX_H = 36, GAP_X = 8, GAP_Y = 30, MIN_FIT = 0.6;
  const place = new Array(nodeCount + 1);
  let leaves = 0, depthMax = 0;
  function layout(uid, depth) {
    depthMax = Math.max(depthMax, depth);
    const kids = children[uid - 1];
    let x;
    if (kids.length === 0) { x = leaves++ * (BOX_W + GAP_X); }
    else {
      kids.forEach((k) => layout(k, depth + 1));
      x = (place[kids[0]].x + place[kids[kids.length - 1]].x) / 2;
    }
    place[uid] = { x: x, y: depth * (BOX_H + GAP_Y) };
  }
  const treeSvg = ui("tree");
  const nodeElements = new Array(nodeCount + 1);
  function clip(text, length) { return text.length > length ? text.slice(0, length - 1) + "…" : text; }
  function drawTree() {
    if (nodeCount === 0) return;
    layout(1, 0);
    const width = Math.max(1, leaves) * (BOX_W + GAP_X) + 20;
    const height = (depthMax + 1) * (BOX_H + GAP_Y) + 20;
    treeSvg.setAttribute("viewBox", `-10 -10 ${width} ${height}`);
    treeSvg.dataset.width = width;
    treeSvg.dataset.height = height;
    const edges = document.createElementNS(SVG, "g");
    treeSvg.appendChild(edges);
    nodes.forEach((n) => {
      if (n.parent === 0) return;
      const from = place[n.parent], to = place[n.uid];
      const path = document.createElementNS(SVG, "path");
      const x1 = from.x + BOX_W / 2, y1 = from.y + BOX_H, x2 = to.x + BOX_W / 2, y2 = to.y;
      const mid = (y1 + y2) / 2;
      path.setAttribute("d", `M${x1},${y1} C${x1},${mid} ${x2},${mid} ${x2},${y2}`);
      path.setAttribute("class", "edge");
      edges.appendChild(path);
    });
    nodes.forEach((n) => {
      const g = document.createElementNS(SVG, "g");
      g.setAttribute("class", "node s0" + (n.learning ? " learning" : ""));
      g.setAttribute("transform", `translate(${place[n.uid].x},${place[n.uid].y})`);
      g.dataset.uid = n.uid;
      g.dataset.status = "IDLE";
      const rect = document.createElementNS(SVG, "rect");
      rect.setAttribute("width", BOX_W);
      rect.setAttribute("height", BOX_H);
      g.appendChild(rect);
      const kind = document.createElementNS(SVG, "text");
      kind.setAttribute("class", "kind");
      kind.setAttribute("x", 6);
      kind.setAttribute("y", n.name !== n.kind ? 14 : 22);
      kind.textContent = clip(n.kind, 17);
      g.appendChild(kind);
      if (n.name !== n.kind) {
        const name = document.createElementNS(SVG, "text");
        name.setAttribute("x", 6);
        name.setAttribute("y", 29);
        name.textContent = clip(n.name, 18);
        g.appendChild(name);
      }
      if (n.learning) {
        // a tab on the box's top edge, clear of the labels
        const tab = document.createElementNS(SVG, "rect");
        tab.setAttribute("class", "tab");
        tab.setAttribute("x", BOX_W - 44);
        tab.setAttribute("y", -7);
        tab.setAttribute("width", 40);
        tab.setAttribute("height", 11);
        g.appendChild(tab);
        const badge = document.createElementNS(SVG, "text");
        badge.setAttribute("class", "badge");
        badge.setAttribute("x", BOX_W - 24);
        badge.setAttribute("y", 2);
        badge.setAttribute("text-anchor", "middle");
        badge.textContent = "learns";
        g.appendChild(badge);
      }
      const tip = document.createElementNS(SVG, "title");
      tip.textContent = `${n.kind} "${n.name}" (uid ${n.uid})` + (n.brain ? `, brain ${n.brain}` : "");
      g.appendChild(tip);
      g.addEventListener("click", () => select(n.uid));
      treeSvg.appendChild(g);
      nodeElements[n.uid] = g;
    });
    applyZoom();
  }
  function applyZoom() {
    const width = Number(treeSvg.dataset.width || 1), height = Number(treeSvg.dataset.height || 1);
    const pane = ui("tree-scroll");
    // fit the width, but never below a scale that keeps the labels legible (then scroll)
    const fit = Math.max(MIN_FIT, Math.min(1, (pane.clientWidth - 4) / width));
    const scale = fit * Math.pow(1.25, state.zoom);
    treeSvg.setAttribute("width", Math.max(50, width * scale));
    treeSvg.setAttribute("height", Math.max(50, height * scale));
  }

  // ---- arena (from above) ---------------------------------------------------------------
  const arena = data.arena;
  const canvas = ui("arena");
  const context = canvas.getContext("2d");
  let extent = 1;
  arena.walls.forEach((w) => {
    // the corners of a wall rotated by (cos, sin) reach this far from the centre
    const reachX = Math.abs(w[4]) * w[2] + Math.abs(w[5]) * w[3];
    const reachY = Math.abs(w[5]) * w[2] + Math.abs(w[4]) * w[3];
    extent = Math.max(extent, Math.abs(w[0]) + reachX, Math.abs(w[1]) + reachY);
  });
  const hasArena = arena.walls.length > 0 || arena.objects.length > 0;
  const TAG_COLOURS = ["#d97706", "#dc2626", "#7c3aed", "#0891b2", "#16a34a", "#db2777", "#65a30d", "#475569"];
  function toCanvas(x, y) {
    const s = canvas.width / (2 * extent * 1.04);
    return [canvas.width / 2 + x * s, canvas.height / 2 - y * s, s];
  }
  function rgb(c) { return `rgb(${Math.round(c[0] * 255)},${Math.round(c[1] * 255)},${Math.round(c[2] * 255)})`; }
  function drawArena(t, d) {
    const ep = t.ep;
    context.clearRect(0, 0, canvas.width, canvas.height);
    if (!hasArena) {
      context.fillStyle = "#6b7280";
      context.font = "14px system-ui";
      context.fillText("a logic-only tree: no arena", 20, 30);
      return;
    }
    context.fillStyle = "#f3f4f6";
    context.fillRect(0, 0, canvas.width, canvas.height);
    const [, , s] = toCanvas(0, 0);
    context.fillStyle = "#6b7280";
    arena.walls.forEach((w) => {
      const [cx, cy] = toCanvas(w[0], w[1]);
      context.save();
      context.translate(cx, cy);
      context.rotate(-Math.atan2(w[5], w[4]));
      context.fillRect(-w[2] * s, -w[3] * s, 2 * w[2] * s, 2 * w[3] * s);
      context.restore();
    });
    const [ax, ay, yaw] = ep.agent[d];
    const [px, py] = toCanvas(ax, ay);
    // ray fan
    const fractions = ep.rayFraction[d] || [];
    if (fractions.length && arena.ray_offsets.length === fractions.length) {
      fractions.forEach((f, i) => {
        const angle = yaw + arena.ray_offsets[i];
        const length = (f === null ? 1 : f) * arena.ray_length;
        const [ex, ey] = toCanvas(ax + Math.cos(angle) * length, ay + Math.sin(angle) * length);
        const tag = ep.rayTag[d][i];
        context.strokeStyle = tag >= 0 ? TAG_COLOURS[tag % TAG_COLOURS.length] : "rgba(120,120,120,0.35)";
        context.lineWidth = tag >= 0 ? 1.4 : 0.8;
        context.beginPath(); context.moveTo(px, py); context.lineTo(ex, ey); context.stroke();
      });
    }
    // objects
    arena.objects.forEach((o, i) => {
      if (!ep.visible[d][i]) return;
      const [ox, oy] = toCanvas(ep.objects[d][i][0], ep.objects[d][i][1]);
      context.fillStyle = rgb(o.colour);
      context.beginPath(); context.arc(ox, oy, Math.max(3, o.radius * s), 0, 2 * Math.PI); context.fill();
      context.fillStyle = "#111";
      context.font = "11px system-ui";
      context.textAlign = "center";
      context.fillText(o.name, ox, oy - Math.max(3, o.radius * s) - 3);
    });
    // trail
    context.strokeStyle = "rgba(37,99,235,0.6)";
    context.lineWidth = 1.5;
    context.beginPath();
    for (let k = 0; k <= d; k++) {
      const [tx, ty] = toCanvas(ep.agent[k][0], ep.agent[k][1]);
      if (k === 0) context.moveTo(tx, ty); else context.lineTo(tx, ty);
    }
    context.stroke();
    // agent
    context.fillStyle = "#2563eb";
    context.beginPath(); context.arc(px, py, Math.max(4, arena.agent_radius * s), 0, 2 * Math.PI); context.fill();
    const [hx, hy] = toCanvas(ax + Math.cos(yaw) * arena.agent_radius * 1.6, ay + Math.sin(yaw) * arena.agent_radius * 1.6);
    context.strokeStyle = "#111"; context.lineWidth = 2;
    context.beginPath(); context.moveTo(px, py); context.lineTo(hx, hy); context.stroke();
  }

  // ---- panel of the selected node -------------------------------------------------------
  function text(tag, content, cls) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    e.textContent = content;
    return e;
  }
  function fmt(v, places) { return v === null || v === undefined ? "–" : Number(v).toFixed(places); }
  function bar(label, p, chosen, masked) {
    const row = document.createElement("div");
    row.className = "bar" + (chosen ? " chosen" : "") + (masked ? " masked" : "");
    row.appendChild(text("span", clip(label, 16)));
    const track = document.createElement("div");
    track.className = "track";
    const fill = document.createElement("div");
    fill.className = "fill";
    fill.style.width = `${Math.max(0, Math.min(1, p || 0)) * 100}%`;
    track.appendChild(fill);
    row.appendChild(track);
    row.appendChild(text("span", fmt(p, 3), "num"));
    return row;
  }
  function table(rows) {
    const t = document.createElement("table");
    rows.forEach(([k, v]) => {
      const tr = document.createElement("tr");
      tr.appendChild(text("td", k));
      tr.appendChild(text("td", v, "num"));
      t.appendChild(tr);
    });
    return t;
  }
  function drawPanel(t, d) {
    const panel = ui("panel");
    panel.replaceChildren();
    const uid = state.selected;
    if (!uid) {
      panel.appendChild(text("p", "Click a node to see its brain, its choices and its rewards.", "hint"));
    } else {
      const n = nodes[uid - 1];
      const status = STATUS[t.statuses[d * t.width + uid]];
      panel.appendChild(text("h2", `${n.kind} "${n.name}"`));
      panel.appendChild(text("div", `uid ${n.uid} · ${n.category} · ${status}` + (n.learning ? " · learning node" : ""), "muted"));
      const answers = t.answersOf[uid];
      if (n.brain) {
        const b = brains[n.brain];
        panel.appendChild(text("h3", "brain"));
        panel.appendChild(text("div", b ? `${b.name}: ${b.algorithm}, ${b.kind} brain` : n.brain));
      }
      if (answers) {
        const a = t.ep.answers[answers.brain];
        const at = lastAtOrBefore(answers.rows.length, (i) => a.decision[answers.rows[i]], d);
        panel.appendChild(text("h3", at < 0 ? "no decision yet" : `decision at t = ${fmt(t.ep.times[a.decision[answers.rows[at]]], 2)} s`));
        if (at >= 0) {
          const row = answers.rows[at];
          const b = brains[answers.brain];
          const action = a.action[row];
          const probs = a.probs[row] || [];
          const mask = a.mask[row] || [];
          const labels = b ? b.actions : probs.map((_, i) => String(i));
          if (b && b.discrete) {
            labels.forEach((label, i) => panel.appendChild(bar(label, probs[i], i === action, mask.length && !mask[i])));
          } else {
            panel.appendChild(text("div", `action ${JSON.stringify(action)}`));
          }
          panel.appendChild(table([["value estimate", fmt(a.value[row], 3)]]));
          if (b && b.kind === "option") {
            const kids = children[uid - 1];
            const chosen = kids[action] ? nodes[kids[action] - 1] : null;
            panel.appendChild(text("h3", "option"));
            panel.appendChild(table([
              ["chosen child", chosen ? chosen.name : String(action)],
              ["still open", kids.filter((_, i) => mask[i]).map((k) => nodes[k - 1].name).join(", ") || "none"],
            ]));
          }
        }
      }
      const rewards = t.rewardsOf[uid];
      if (rewards) {
        const at = lastAtOrBefore(rewards.decisions.length, (i) => rewards.decisions[i], d);
        const sums = at < 0 ? data.rewardTerms.map(() => 0) : rewards.sums[at];
        const total = sums.reduce((x, y) => x + y, 0);
        panel.appendChild(text("h3", "reward so far"));
        panel.appendChild(table([...data.rewardTerms.map((term, k) => [term, fmt(sums[k], 3)]).filter((r) => r[1] !== "0.000"), ["total", fmt(total, 3)]]));
      }
    }
    // blackboard as of this decision
    const ep = t.ep;
    const upto = lastAtOrBefore(ep.bbDecision.length, (i) => ep.bbDecision[i], d);
    if (upto >= 0) {
      const values = {};
      for (let i = 0; i <= upto; i++) values[data.blackboard_keys[ep.bbKey[i]]] = ep.bbValue[i];
      panel.appendChild(text("h3", "blackboard"));
      panel.appendChild(table(Object.entries(values).map(([k, v]) => [k, clip(String(v), 28)])));
    }
  }

  // ---- the current decision ---------------------------------------------------------------
  let shown = -1;
  function render() {
    const t = tables(state.episode);
    const d = Math.max(0, Math.min(t.rows - 1, state.decision));
    state.decision = d;
    const base = d * t.width;
    for (let uid = 1; uid <= nodeCount; uid++) {
      const s = t.statuses[base + uid];
      const g = nodeElements[uid];
      if (!g) continue;
      if (g.dataset.status !== STATUS[s] || shown < 0) {
        g.dataset.status = STATUS[s];
        g.setAttribute("class", `node s${s}` + (nodes[uid - 1].learning ? " learning" : "") + (uid === state.selected ? " selected" : ""));
      }
    }
    shown = d;
    drawArena(t, d);
    drawPanel(t, d);
    const ep = t.ep;
    ui("scrub").max = t.rows - 1;
    ui("scrub").value = d;
    ui("clock").textContent = `t = ${fmt(ep.times[d], 2)} s · decision ${d} / ${t.rows - 1}`;
    const sums = t.eventSums[d];
    const parts = [`score ${fmt(ep.scores[d], 1)}`].concat(data.events.map((e, k) => `${e.replace(/_/g, " ")} ${sums[k]}`));
    ui("score-line").textContent = hasArena ? parts.join(" · ") : "";
    document.body.dataset.decision = d;
  }
  function select(uid) {
    if (nodeElements[state.selected]) nodeElements[state.selected].classList.remove("selected");
    state.selected = uid;
    if (nodeElements[uid]) nodeElements[uid].classList.add("selected");
    render();
  }
  function setEpisode(index) {
    state.episode = index;
    state.decision = 0;
    shown = -1;
    ui("episode").value = String(index);
    const ep = data.episodes[index];
    ui("summary").textContent = `score ${fmt(ep.score, 1)} · time ${fmt(ep.time, 2)} s · ${ep.outcome}`;
    render();
  }
  function setDecision(d) { state.decision = d; render(); }

  // ---- playback ---------------------------------------------------------------------------
  let last = null;
  function frame(now) {
    if (!state.playing) { last = null; return; }
    const t = tables(state.episode);
    if (last !== null) {
      state.clock += ((now - last) / 1000) * Number(ui("speed").value);
      const times = t.ep.times;
      let d = state.decision;
      while (d < t.rows - 1 && times[d + 1] <= state.clock) d++;
      if (d !== state.decision) setDecision(d);
      if (d >= t.rows - 1) { togglePlay(false); return; }
    }
    last = now;
    requestAnimationFrame(frame);
  }
  function togglePlay(on) {
    state.playing = on === undefined ? !state.playing : on;
    ui("play").textContent = state.playing ? "⏸" : "▶";
    if (state.playing) {
      const t = tables(state.episode);
      if (state.decision >= t.rows - 1) setDecision(0);
      state.clock = t.ep.times[state.decision];
      requestAnimationFrame(frame);
    }
  }

  // ---- wiring -----------------------------------------------------------------------------
  ui("title").textContent = `${data.tree}` + (data.scenario ? ` · ${data.scenario}` : "");
  ui("legend").replaceChildren(...STATUS.flatMap((s, i) => {
    const swatch = document.createElement("i");
    swatch.style.background = COLOURS[i];
    return [swatch, document.createTextNode(s.toLowerCase())];
  }));
  data.episodes.forEach((ep, i) => {
    const option = document.createElement("option");
    option.value = String(i);
    option.textContent = `#${ep.index}: score ${fmt(ep.score, 1)}, ${fmt(ep.time, 1)} s, ${ep.outcome}`;
    ui("episode").appendChild(option);
  });
  ui("episode").addEventListener("change", (e) => setEpisode(Number(e.target.value)));
  ui("scrub").addEventListener("input", (e) => { togglePlay(false); setDecision(Number(e.target.value)); });
  ui("first").addEventListener("click", () => { togglePlay(false); setDecision(0); });
  ui("back").addEventListener("click", () => { togglePlay(false); setDecision(state.decision - 1); });
  ui("forward").addEventListener("click", () => { togglePlay(false); setDecision(state.decision + 1); });
  ui("play").addEventListener("click", () => togglePlay());
  ui("zoom-in").addEventListener("click", () => { state.zoom++; applyZoom(); });
  ui("zoom-out").addEventListener("click", () => { state.zoom--; applyZoom(); });
  ui("zoom-fit").addEventListener("click", () => { state.zoom = 0; applyZoom(); });
  window.addEventListener("resize", applyZoom);
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); togglePlay(); }
    else if (e.key === "ArrowLeft") { togglePlay(false); setDecision(state.decision - 1); }
    else if (e.key === "ArrowRight") { togglePlay(false); setDecision(state.decision + 1); }
  });
  drawTree();
  if (data.episodes.length) setEpisode(0);
  window.mdrlbtView = { setEpisode, setDecision, select, state, togglePlay };
})();
