// The gnbench leaderboard page: one script, no build step, no network but this server's /api.
// Routes: #/ (suites), #/standings/SUITE/SPLIT, #/submission/ID, #/replay/ID/N[?step=K] (the
// replay of a public submission's episode N, drawn by replay.js).
"use strict";

const view = document.getElementById("view");
const crumbs = document.getElementById("crumbs");
let timer = null;  // the live status poll of the page shown

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k.startsWith("data-")) e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

function svgEl(tag, attrs = {}, text) {
  const e = document.createElementNS("http://www.w3.org/2000/svg", tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

async function api(path) {
  const r = await fetch(path, { cache: "no-store" });
  const body = await r.json();
  if (!r.ok) throw new Error(`${body.code}: ${body.message}`);
  return body;
}

const pct = (x) => (100 * (x || 0)).toFixed(1);
const rate = (c) => (c && c.attempts ? c.successes / c.attempts : 0);
const cell = (c) => (c && c.attempts ? `${pct(rate(c))} (${c.successes}/${c.attempts})` : "-");
const stateName = (s) => String(s).replace("JOB_", "").toLowerCase();
const link = (href, text) => el("a", { href }, text);
// An entry's address: a link only when it is http(s) (the server refuses others; old rows aside).
const urlLink = (u) => (/^https?:\/\//i.test(u) ? link(u, u) : el("span", {}, u));

// A 95% interval drawn on a 0-100% scale: the bar is the success rate, the whisker the interval.
function intervalSvg(score) {
  const w = 160, h = 18, x = (f) => 4 + f * (w - 8);
  const s = svgEl("svg", { width: w, height: h, class: "interval", role: "img",
    "aria-label": `${pct(score.wilson_low)}-${pct(score.wilson_high)}%` });
  s.append(svgEl("rect", { x: 4, y: 8, width: w - 8, height: 2, fill: "#e3e6ea" }));
  s.append(svgEl("rect", { x: 4, y: 5, width: Math.max(1, x(rate(score.success)) - 4), height: 8,
    fill: "#7aa7d6" }));
  s.append(svgEl("line", { x1: x(score.wilson_low), x2: x(score.wilson_high), y1: 9, y2: 9,
    stroke: "#1d2b3a", "stroke-width": 2 }));
  for (const f of [score.wilson_low, score.wilson_high])
    s.append(svgEl("line", { x1: x(f), x2: x(f), y1: 3, y2: 15, stroke: "#1d2b3a", "stroke-width": 2 }));
  return s;
}

// A horizontal bar chart of success rates by key.
function barChart(title, cells, order) {
  const keys = (order || Object.keys(cells).sort()).filter((k) => cells[k]);
  const rowH = 22, labelW = 120, barW = 300, h = 24 + rowH * keys.length;
  const s = svgEl("svg", { width: labelW + barW + 110, height: h, class: "chart", role: "img",
    "aria-label": title });
  s.append(svgEl("text", { x: 0, y: 14, "font-weight": "600" }, title));
  keys.forEach((k, i) => {
    const y = 24 + i * rowH, r = rate(cells[k]);
    s.append(svgEl("text", { x: 0, y: y + 14 }, k));
    s.append(svgEl("rect", { x: labelW, y: y + 3, width: barW, height: 14, fill: "#eef1f5" }));
    s.append(svgEl("rect", { x: labelW, y: y + 3, width: Math.max(1, r * barW), height: 14,
      fill: "#7aa7d6", "data-key": k, "data-rate": r.toFixed(4) }));
    s.append(svgEl("text", { x: labelW + barW + 6, y: y + 14 }, cell(cells[k])));
  });
  return s;
}

function setCrumbs(...parts) {
  crumbs.replaceChildren(...parts.flatMap((p) => [document.createTextNode(" / "), p]));
}

function showError(e) {
  view.replaceChildren(el("p", { class: "error" }, e.message || String(e)));
}

async function suitesPage() {
  setCrumbs();
  const r = await api("/api/suites");
  const out = [el("h1", {}, "Benchmark suites")];
  for (const suite of r.suites || []) {
    out.push(el("h2", {}, `${suite.name} (version ${suite.version})`));
    out.push(el("p", { class: "muted" }, suite.description || ""));
    const t = el("table", { class: "splits" });
    t.append(el("tr", {}, ...["split", "", "areas", "tasks", "episodes", "digest", "daily limit", ""]
      .map((h) => el("th", {}, h))));
    for (const sp of suite.splits || []) {
      t.append(el("tr", {},
        el("td", {}, sp.available ? link(`#/standings/${suite.name}/${sp.name}`, sp.name) : sp.name),
        el("td", {}, sp.hidden ? el("span", { class: "badge hidden" }, "hidden") : ""),
        el("td", {}, (sp.areas || []).join(", ") || "-"),
        el("td", {}, sp.tasks),
        el("td", { class: "num" }, sp.episodes),
        el("td", {}, el("code", {}, (sp.digest || "-").slice(0, 12))),
        el("td", {}, sp.daily_submissions ? `${sp.daily_submissions} a day` : "none"),
        el("td", { class: "muted" }, sp.available ? sp.description : `unavailable: ${sp.unavailable}`)));
    }
    out.push(t);
  }
  view.replaceChildren(...out);
}

// Sorts a table's body rows by the clicked header's column (data-sort values, numbers first).
function makeSortable(table) {
  const heads = [...table.querySelectorAll("th")];
  heads.forEach((th, col) => {
    if (!th.classList.contains("sortable")) return;
    th.addEventListener("click", () => {
      const asc = !th.classList.contains("sorted-asc");
      heads.forEach((h) => h.classList.remove("sorted-asc", "sorted-desc"));
      th.classList.add(asc ? "sorted-asc" : "sorted-desc");
      const body = table.tBodies[0];
      const rows = [...body.rows];
      const key = (r) => r.cells[col].dataset.sort ?? r.cells[col].textContent;
      rows.sort((a, b) => {
        const x = key(a), y = key(b), nx = parseFloat(x), ny = parseFloat(y);
        const c = !isNaN(nx) && !isNaN(ny) ? nx - ny : String(x).localeCompare(String(y));
        return asc ? c : -c;
      });
      body.append(...rows);
    });
  });
}

async function standingsPage(suite, split, refreshOf) {
  const here = location.hash;
  setCrumbs(link("#/", "suites"), el("span", {}, `${suite} / ${split}`));
  const [r, subs] = await Promise.all([
    api(`/api/standings/${encodeURIComponent(suite)}/${encodeURIComponent(split)}`),
    api(`/api/submissions?suite=${encodeURIComponent(suite)}&split=${encodeURIComponent(split)}&active=true`),
  ]);
  if (location.hash !== here) return;  // the reader has moved on
  const t = el("table", { id: "standings" });
  const heads = [["rank", "num"], ["method", ""], ["owner", ""], ["success %", "num"],
    ["95% interval", ""], ["plan completion %", "num"], ["episodes", "num"], ["vs next", ""],
    ["submitted", ""]];
  t.append(el("thead", {}, el("tr", {}, ...heads.map(([h, c]) =>
    el("th", { class: `sortable ${c}` }, h)))));
  const body = el("tbody");
  for (const row of r.rows || []) {
    const s = row.score, j = row.job;
    const vs = row.sign_test_p === undefined ? "" : row.better_than_next
      ? el("span", { class: "badge better" }, `better, p = ${row.sign_test_p.toPrecision(3)}`)
      : `not beyond chance, p = ${row.sign_test_p.toPrecision(3)}`;
    body.append(el("tr", { "data-id": j.id },
      el("td", { class: "num rank" }, row.rank),
      el("td", { class: "method" }, link(`#/submission/${j.id}`, j.entry.name)),
      el("td", { class: "owner" }, j.owner),
      el("td", { class: "num success", "data-sort": rate(s.success) }, pct(rate(s.success))),
      el("td", { "data-sort": s.wilson_low }, intervalSvg(s)),
      el("td", { class: "num completion", "data-sort": s.plan_completion || 0 }, pct(s.plan_completion)),
      el("td", { class: "num" }, s.success.attempts),
      el("td", { "data-sort": row.sign_test_p ?? 2 }, vs),
      el("td", { "data-sort": j.created_unix }, new Date(j.created_unix * 1000).toISOString().slice(0, 16).replace("T", " "))));
  }
  t.append(body);
  makeSortable(t);
  const live = (subs.submissions || []).filter((x) => ["JOB_QUEUED", "JOB_RUNNING"].includes(x.job.state));
  const liveTable = el("table", { id: "live" });
  for (const x of live) {
    liveTable.append(el("tr", {}, el("td", {}, link(`#/submission/${x.job.id}`, x.job.entry.name)),
      el("td", {}, x.job.owner), el("td", { class: `state-${stateName(x.job.state)}` }, x.summary)));
  }
  const key = (r.rows || []).map((x) => x.job.id).join(",");
  // While submissions run, the page follows them; the ranked table (and its sorting) is drawn
  // again only when a finished submission joins it.
  if (live.length) timer = setTimeout(() => standingsPage(suite, split, key), 2000);
  const old = document.getElementById("live-section");
  if (refreshOf === key && old) {
    old.replaceChildren(...(live.length ? [el("h2", {}, "In progress"), liveTable] : []));
    return;
  }
  view.replaceChildren(el("h1", {}, `${suite} / ${split}`),
    el("p", { class: "muted" }, `digest ${r.digest}; ${(r.rows || []).length} finished submissions, ranked by success, then plan completion`),
    t, el("section", { id: "live-section" }, ...(live.length ? [el("h2", {}, "In progress"), liveTable] : [])));
}

async function submissionPage(id) {
  const here = location.hash;
  const r = await api(`/api/submissions/${encodeURIComponent(id)}`);
  if (location.hash !== here) return;
  const st = r.submission, j = st.job;
  setCrumbs(link("#/", "suites"), link(`#/standings/${j.suite}/${j.split}`, `${j.suite} / ${j.split}`),
    el("span", {}, j.entry.name));
  const out = [el("h1", {}, j.entry.name),
    el("p", {}, `${j.owner} · ${j.method} ${j.spec.agent} · ${j.id}`),
    el("p", { id: "status", class: `state-${stateName(j.state)}` }, st.summary)];
  if (j.entry.url) out.push(el("p", { class: "url" }, urlLink(j.entry.url)));
  if (j.entry.description) out.push(el("p", { class: "muted" }, j.entry.description));
  out.push(el("p", { class: "muted" }, st.quota));
  if (j.state === "JOB_DONE") {
    const s = r.score;
    out.push(el("h2", {}, "Table I"));
    const t = el("table", { id: "table1" });
    t.append(el("tr", {}, ...["area", "success %", "plan completion %", "episodes", "cf", "fd", "tl", "tr", "s"]
      .map((h) => el("th", {}, h))));
    for (const a of r.report.areas || []) {
      t.append(el("tr", { "data-area": a.area }, el("td", {}, a.area),
        el("td", { class: "num success" }, pct(rate(a.success))),
        el("td", { class: "num" }, pct(a.plan_completion)),
        el("td", { class: "num" }, a.tasks),
        ...["cf", "fd", "tl", "tr", "s"].map((b) => el("td", { class: "num" }, cell((a.per_behavior || {})[b])))));
    }
    t.append(el("tr", { "data-area": "all" }, el("td", {}, el("b", {}, "all")),
      el("td", { class: "num success" }, el("b", {}, pct(rate(s.success)))),
      el("td", { class: "num" }, pct(s.plan_completion)),
      el("td", { class: "num" }, s.success.attempts),
      ...["cf", "fd", "tl", "tr", "s"].map((b) => el("td", { class: "num" }, cell((s.per_behavior || {})[b])))));
    out.push(t);
    out.push(el("p", {}, `95% Wilson interval ${pct(s.wilson_low)}-${pct(s.wilson_high)}%`));
    out.push(barChart("success by area", s.per_area));
    out.push(barChart("success by behaviour (attempts)", s.per_behavior, ["cf", "fd", "tl", "tr", "s"]));
    const f = Object.entries(s.failures || {});
    if (f.length) {
      out.push(el("h2", {}, "Failures"));
      const ft = el("table", { id: "failures" });
      for (const [k, n] of f) ft.append(el("tr", {}, el("td", {}, k), el("td", { class: "num" }, n)));
      out.push(ft);
    }
    const hidden = (r.report.areas || []).length > 0 && !r.report.csv;
    if (!hidden) {
      const pics = el("div", { class: "pictures" });
      const outcomes = atob(s.outcomes || "");
      for (let i = 0; i < j.total; i++) {
        pics.append(el("figure", {}, link(`#/replay/${j.id}/${i}`, el("img", {
          src: `/api/submissions/${j.id}/episodes/${i}.png`, loading: "lazy", alt: `episode ${i}` })),
          el("figcaption", {}, `episode ${i}: ${outcomes.charCodeAt(i) === 1 ? "success" : "failed"} · `,
            link(`#/replay/${j.id}/${i}`, "replay"))));
      }
      out.push(await gallery(j.id), el("h2", {}, "All episodes"), pics);
    } else {
      out.push(el("p", { class: "muted" }, "A hidden split: aggregate figures only, no episode pictures."));
    }
  } else if (j.state === "JOB_QUEUED" || j.state === "JOB_RUNNING") {
    timer = setTimeout(route, 2000);
  }
  view.replaceChildren(...out);
}

// The failed episodes grouped by the judge's cause, each with its picture, where it failed and a
// link to its replay at the failing step.
async function gallery(id) {
  const g = await api(`/api/submissions/${encodeURIComponent(id)}/failures`);
  const section = el("section", { id: "gallery" }, el("h2", {}, "Failure gallery"));
  const byCause = {};
  for (const f of g.failures || []) (byCause[f.outcome] = byCause[f.outcome] || []).push(f);
  if (!(g.failures || []).length) section.append(el("p", { class: "muted" }, "No failed episode."));
  for (const cause of Object.keys(byCause).sort()) {
    const group = el("div", { class: "gallery", "data-cause": cause });
    for (const f of byCause[cause]) {
      const where = f.behavior ? `${f.behavior} on edge ${f.edge} (${f.from_node} -> ${f.to_node})` : "never ran";
      const caption = el("figcaption", {}, `episode ${f.index} (task ${f.task_id}): ${where}`,
        el("br"), f.reason || "");
      const fig = el("figure", { "data-index": f.index, "data-cause": f.outcome, "data-step": f.step });
      if (f.step >= 0) {
        fig.append(link(`#/replay/${id}/${f.index}?step=${f.step}`, el("img", {
          src: `/api/submissions/${id}/episodes/${f.index}.png`, loading: "lazy", alt: `episode ${f.index}` })));
      }
      fig.append(caption);
      group.append(fig);
    }
    section.append(el("h3", {}, `${cause} (${byCause[cause].length})`), group);
  }
  return section;
}

async function replayPage(id, index, step) {
  const here = location.hash;
  // The replay is drawn as soon as it arrives; the submission (a larger answer) only names the
  // crumbs and the heading when it comes.
  const sub = api(`/api/submissions/${encodeURIComponent(id)}`);
  const r = await api(`/api/submissions/${encodeURIComponent(id)}/episodes/${index}/replay`);
  if (location.hash !== here) return;
  const base = `/api/submissions/${encodeURIComponent(id)}/episodes/${index}`;
  const heading = el("h1", {}, `${id}: episode ${index}`);
  sub.then((g) => {
    const j = g.submission.job;
    if (location.hash !== here) return;
    heading.textContent = `${j.entry.name}: episode ${index}`;
    setCrumbs(link("#/", "suites"), link(`#/standings/${j.suite}/${j.split}`, `${j.suite} / ${j.split}`),
      link(`#/submission/${j.id}`, j.entry.name), el("span", {}, `episode ${index}`));
  }).catch(() => {});
  const box = el("div", { id: "replay-box" });
  view.replaceChildren(heading,
    el("p", { class: "muted" }, `${r.area}, task ${r.episode.task_id}, ${r.episode.steps} steps; ` +
      "space plays and pauses, the arrows step"), box);
  GnbenchReplay.mount(box, r, {
    map: `${base}/map.png`,
    depthElement: () => el("img", { width: 320, height: 240, alt: "depth" }),
    depth: (k, img) => { img.src = `${base}/depth/${k}.png`; img.dataset.step = k; },
  }, step);
}

async function route() {
  clearTimeout(timer);
  const [path, query] = location.hash.replace(/^#\/?/, "").split("?");
  const parts = path.split("/").map(decodeURIComponent);
  const step = Number(new URLSearchParams(query || "").get("step") || 0);
  try {
    if (parts[0] === "standings" && parts.length === 3) await standingsPage(parts[1], parts[2]);
    else if (parts[0] === "replay" && parts.length === 3) await replayPage(parts[1], Number(parts[2]), step);
    else if (parts[0] === "submission" && parts.length === 2) await submissionPage(parts[1]);
    else await suitesPage();
    document.body.dataset.loaded = location.hash || "#/";
  } catch (e) {
    showError(e);
    document.body.dataset.loaded = "error";
  }
}

window.addEventListener("hashchange", route);
route();
