// An episode's replay, shared by the leaderboard page (server/web) and gnbench-eval's offline
// index.html (server/replay/offline_html.cc): GnbenchReplay.mount(container, replay, source, step)
// draws proto Replay (protobuf JSON) with its controls. `source.map` is the map picture's URL;
// `source.depth(k, element)` shows step k's depth in the depth element (an <img> fed by URL on the
// page, a <canvas> cut from a sheet of previews offline). The robot marker (id="robot") carries
// the shown step and its pose in metres: data-step, data-x, data-y.
"use strict";

window.GnbenchReplay = (() => {
  const SVG = "http://www.w3.org/2000/svg";
  const BEHAVIORS = ["cf", "fd", "tl", "tr", "s"];
  const node = (tag, attrs = {}, text) => {
    const e = tag.startsWith("svg:") ? document.createElementNS(SVG, tag.slice(4))
      : document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const behaviorName = (b) => (b >= 0 && b < 5 ? BEHAVIORS[b] : "-");

  // Metres to map-picture pixels, and the view: the plan's and the path's bounds, 1.5 m around.
  function frameOf(replay) {
    const nodes = replay.nodes || [], plan = replay.plan || [], trace = replay.episode.trace || [];
    const px = (x) => ((x - replay.origin_x) / replay.resolution + 0.5) * replay.scale;
    const py = (y) => (replay.rows - 1 - (y - replay.origin_y) / replay.resolution + 0.5) * replay.scale;
    const xs = [...plan.map((i) => px(nodes[i].x)), ...trace.map((s) => px(s.pose.x))];
    const ys = [...plan.map((i) => py(nodes[i].y)), ...trace.map((s) => py(s.pose.y))];
    const pad = (1.5 / replay.resolution) * replay.scale;
    const x0 = Math.min(...xs) - pad, y0 = Math.min(...ys) - pad;
    const side = Math.max(Math.max(...xs) - x0, Math.max(...ys) - y0) + pad;
    return { px, py, x0, y0, side, unit: side / 480 };  // unit: map pixels per screen pixel
  }

  // The map with the plan; the path and the robot are redrawn by `show`.
  function mapView(replay, source, f) {
    const nodes = replay.nodes || [], plan = replay.plan || [], u = f.unit;
    const svg = node("svg:svg", { id: "replay-map", viewBox: `${f.x0} ${f.y0} ${f.side} ${f.side}`,
      width: 480, height: 480, role: "img", "aria-label": "map, plan and path" });
    svg.append(node("svg:image", { href: source.map, x: 0, y: 0, width: replay.map_width,
      height: replay.map_height }));
    svg.append(node("svg:polyline", { fill: "none", stroke: "#36c", "stroke-opacity": 0.6,
      "stroke-width": 4 * u, id: "plan-line",
      points: plan.map((i) => `${f.px(nodes[i].x)},${f.py(nodes[i].y)}`).join(" ") }));
    plan.forEach((i, j) => svg.append(node("svg:circle", { cx: f.px(nodes[i].x), cy: f.py(nodes[i].y),
      r: 4 * u, fill: j === 0 ? "#2a7" : j === plan.length - 1 ? "#c33" : "#36c" })));
    const path = node("svg:polyline", { fill: "none", stroke: "#d43", "stroke-width": 2.5 * u,
      "stroke-linejoin": "round", id: "path" });
    const robot = node("svg:g", { id: "robot" });
    robot.append(node("svg:circle", { r: 6 * u, fill: "#2a7", stroke: "#000", "stroke-width": u }));
    const heading = node("svg:line", { stroke: "#000", "stroke-width": 2 * u });
    robot.append(heading);
    svg.append(path, robot);
    return { svg, path, robot, heading };
  }

  // The depth, the step's figures, the plan's behaviours and the ending.
  function sidePanel(replay, source) {
    const ep = replay.episode, nodes = replay.nodes || [], plan = replay.plan || [];
    const nodeName = (i) => (i >= 0 && i < nodes.length ? nodes[i].name : "-");
    const depth = source.depthElement();
    depth.id = "depth";
    const info = node("div", { class: "replay-info" });
    const chips = node("div", { class: "replay-plan", id: "plan" });
    (replay.behaviors || []).forEach((b, e) => chips.append(node("span",
      { class: "chip", "data-edge": e, title: `${nodeName(plan[e])} -> ${nodeName(plan[e + 1])}` }, b)));
    const ending = node("p", { class: `replay-ending ${ep.outcome === "success" ? "ok" : "bad"}`,
      id: "ending" }, `${ep.outcome}${ep.reason && ep.reason !== ep.outcome ? ": " + ep.reason : ""}` +
      (replay.failed_step !== undefined ? ` (step ${replay.failed_step}, edge ${replay.failed_edge}` +
        ` ${replay.failed_behavior})` : ""));
    const side = node("div", { class: "replay-side" });
    side.append(depth, info, chips, ending);
    return { side, depth, info, chips, nodeName };
  }

  function controlBar(steps) {
    const c = {
      play: node("button", { id: "play", type: "button" }, "play"),
      back: node("button", { id: "back", type: "button", title: "left arrow" }, "◀ step"),
      forward: node("button", { id: "forward", type: "button", title: "right arrow" }, "step ▶"),
      speed: node("select", { id: "speed", title: "playback speed" }),
      scrub: node("input", { id: "scrub", type: "range", min: 0, max: Math.max(0, steps - 1), value: 0 }),
    };
    for (const s of [1, 2, 4, 8, 16]) c.speed.append(node("option", { value: s }, `${s}x`));
    c.bar = node("div", { class: "replay-controls" });
    c.bar.append(c.play, c.back, c.forward, c.speed, c.scrub);
    return c;
  }

  // The step's figures in the side panel.
  function stepInfo(replay, p, s) {
    const ep = replay.episode, plan = replay.plan || [];
    return [
      node("div", { id: "step" }, `step ${s.step} / ${ep.steps} · t = ${(s.step * replay.step_seconds).toFixed(1)} s`),
      node("div", { id: "command" }, `v = ${s.v.toFixed(2)} m/s · w = ${s.w.toFixed(2)} rad/s${s.contact ? " · contact" : ""}`),
      node("div", { id: "behaviour" }, `behaviour: plan ${behaviorName(s.true_behavior)}, agent ${behaviorName(s.agent_behavior)}`),
      node("div", { id: "node" }, `at ${p.nodeName(s.node)} (plan node ${s.plan_index + 1} / ${plan.length})`),
      ...(s.agent_node !== undefined ? [node("div", { id: "agent-node" }, `agent says: ${p.nodeName(s.agent_node)}`)] : []),
    ];
  }

  function mount(container, replay, source, startStep) {
    const trace = replay.episode.trace || [], edges = (replay.behaviors || []).length;
    const f = frameOf(replay), m = mapView(replay, source, f), p = sidePanel(replay, source);
    const c = controlBar(trace.length), panels = node("div", { class: "replay" });
    panels.append(m.svg, p.side);
    container.replaceChildren(panels, c.bar);
    let k = 0, timer = null;
    function show(step) {
      k = Math.max(0, Math.min(trace.length - 1, step));
      const s = trace[k];
      if (!s) return;
      const r = 14 * f.unit;
      m.robot.setAttribute("transform", `translate(${f.px(s.pose.x)} ${f.py(s.pose.y)})`);
      m.heading.setAttribute("x2", r * Math.cos(s.pose.yaw));
      m.heading.setAttribute("y2", -r * Math.sin(s.pose.yaw));
      Object.assign(m.robot.dataset, { step: k, x: s.pose.x, y: s.pose.y });
      m.robot.firstChild.setAttribute("fill", s.contact ? "#e80" : "#2a7");
      m.path.setAttribute("points", trace.slice(0, k + 1).map((t) => `${f.px(t.pose.x)},${f.py(t.pose.y)}`).join(" "));
      source.depth(k, p.depth);
      p.info.replaceChildren(...stepInfo(replay, p, s));
      const current = Math.max(0, Math.min(edges - 1, s.plan_index));
      [...p.chips.children].forEach((ch, e) => { ch.className = e < current ? "chip done" : e === current ? "chip now" : "chip"; });
      c.scrub.value = k;
      container.dataset.step = k;
    }
    function stop() { clearInterval(timer); timer = null; c.play.textContent = "play"; }
    function start() {
      if (k >= trace.length - 1) show(0);
      c.play.textContent = "pause";
      timer = setInterval(() => { if (k >= trace.length - 1) stop(); else show(k + 1); },
        1000 * replay.step_seconds / Number(c.speed.value));
    }
    const toggle = () => (timer ? stop() : start());
    c.play.onclick = toggle;
    c.back.onclick = () => { stop(); show(k - 1); };
    c.forward.onclick = () => { stop(); show(k + 1); };
    c.speed.onchange = () => { if (timer) { stop(); start(); } };
    c.scrub.oninput = () => { stop(); show(Number(c.scrub.value)); };
    const keys = (ev) => {
      if (!container.isConnected) return document.removeEventListener("keydown", keys);
      if (ev.target.tagName === "INPUT" && ev.target !== c.scrub) return;
      if (ev.key === " ") { ev.preventDefault(); toggle(); }
      else if (ev.key === "ArrowLeft") { ev.preventDefault(); stop(); show(k - 1); }
      else if (ev.key === "ArrowRight") { ev.preventDefault(); stop(); show(k + 1); }
    };
    document.addEventListener("keydown", keys);
    show(startStep || 0);
    return { show, stop };
  }
  return { mount };
})();
