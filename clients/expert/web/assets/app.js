// The ARL rating page. The queue and the acks arrive by Server-Sent Events from arl-expert web;
// ratings go back by POST /api/rate. The page draws and measures; arl-expert validates every
// value it sends. Keyboard first: the same keys as the terminal client.
"use strict";

const $ = (id) => document.getElementById(id);
const state = {
  queries: [],            // pending, oldest first, as the server orders them
  acks: new Map(),        // sequence -> ack
  skipped: new Map(),     // key -> times skipped (a skipped query goes to the back)
  current: null,          // the query shown
  shownAt: 0,             // performance.now() when the current query was first shown
  value: null,            // the bar's value
  typed: "",              // digits typed so far
  fresh: false,           // the field shows a value set by the bar or the arrows: typing replaces it
  submitting: null,       // {key, t0, rating}
  history: [],            // this session's ratings
  lastLatency: null,
  expert: "",
  answered: [],           // {experiment_id, query_id, by}: queries answered by anyone, latest last
  outcomeRange: {},
  firstShown: new Map(),
  rated: [],              // {q, rating}: this page's accepted ratings, for the calibration anchors
  anchorShown: null,      // the anchor drawn in the viewer instead of the current query
  revealed: false,        // the model's prediction for the current query has been shown
  own: [],                // this expert's accepted ratings with their versions, latest change first (server)
  seen: new Map(),        // key -> query as shown: amending shows it again
  amending: null,         // {entry}: the bar now sets a correction of that rating
  surpriseArmed: null,    // "key value": a surprising value the expert was asked to look at again  // key -> performance.now() of the first showing       // experiment -> {lo, hi} over the outcomes seen
};
const bench = (window.arlBench = { visible: [], ack: [] });
const keyOf = (q) => q.experiment_id + "/" + q.query_id;

// ---------- the event stream ----------
function connect() {
  const es = new EventSource("/api/events");
  es.onopen = () => setHealth(true);
  es.onerror = () => setHealth(false);  // EventSource reconnects by itself
  es.addEventListener("state", (e) => onState(JSON.parse(e.data)));
}

function setHealth(up) {
  const h = $("health");
  h.className = "health " + (up ? "connected" : "reconnecting");
  const lat = state.lastLatency == null ? "" : " · last round trip " + state.lastLatency.toFixed(0) + " ms";
  h.textContent = (up ? "connected" : "reconnecting…") + lat;
}

function onState(s) {
  state.expert = s.expert_id;
  $("who").textContent = "expert " + s.expert_id +
      (s.experiment_filter ? " · experiment " + s.experiment_filter : " · every experiment");
  const before = new Set(state.queries.map(keyOf));
  state.queries = s.queries;
  state.answered = s.answered || [];
  state.own = s.history || [];
  const fresh = state.queries.some((q) => !before.has(keyOf(q)));
  // Latency figures (bench/web_latency.sh): publication (the DDS source timestamp, same machine
  // clock) to the query being in the page.
  for (const q of state.queries) {
    if (!before.has(keyOf(q)) && q.published_ms > 0) bench.visible.push(Date.now() - q.published_ms);
  }
  if (fresh && document.hidden && $("sound").checked) beep();
  for (const a of s.acks) {
    if (!state.acks.has(a.sequence)) { state.acks.set(a.sequence, a); onAck(a); }
  }
  renderQueue();
  chooseCurrent();
  renderProgress(s.experiments || []);
  renderHistory();
  state.demos = s.demonstrations || [];
  onDemos(state.demos);
}

// The learner's progress (ExperimentStatus) and a small curve of its predicted reward.
const curves = {};  // experiment -> [[iteration, mean predicted reward]]
function renderProgress(list) {
  const el = $("progress");
  if (!list.length) return;
  el.innerHTML = list.map((e) => {
    const c = (curves[e.experiment_id] = curves[e.experiment_id] || []);
    if (!c.length || c[c.length - 1][0] !== e.iteration) c.push([e.iteration, e.mean_predicted_reward]);
    return "<div><b>" + esc(e.experiment_id) + "</b> (" + esc(e.task) + ")" + (e.finished ? " finished" : "") +
        '<div class="sub">iteration ' + e.iteration + " · rollouts " + e.rollouts + "/" + e.total_rollouts +
        " · " + e.queries + (e.queries === 1 ? " query" : " queries") + " so far" +
        (e.query_budget > 0 ? ", " + Math.max(0, e.query_budget - e.queries) + " left of " + e.query_budget : " (no budget limit)") +
        " · predicted reward " + fmt(e.mean_predicted_reward) + "</div>" +
        (e.asking ? '<div class="sub asking">' + esc(e.asking) + "</div>" : "") + "</div>";
  }).join("");
  const c = curves[(state.current || list[0]).experiment_id] || [];
  const svg = $("curve");
  if (c.length < 2) { svg.innerHTML = ""; return; }
  const xs = c.map((p) => p[0]), ys = c.map((p) => p[1]);
  const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const X = (x) => 4 + (x - x0) / (x1 - x0 || 1) * 218, Y = (y) => 54 - (y - y0) / (y1 - y0 || 1) * 48;
  svg.innerHTML = '<polyline fill="none" stroke="#1f6feb" stroke-width="1.5" points="' +
      c.map((p) => X(p[0]) + "," + Y(p[1])).join(" ") + '"/>' +
      '<text x="222" y="10" font-size="10" text-anchor="end" fill="#69727d">' + fmt(y1) + "</text>" +
      '<text x="222" y="58" font-size="10" text-anchor="end" fill="#69727d">' + fmt(y0) + "</text>";
}

// ---------- the queue ----------
// Queries another expert is looking at (their claim came first) go last; then the fewest skips,
// then the oldest.
function ordered() {
  return state.queries.slice().sort((a, b) =>
      (a.claimed_by ? 1 : 0) - (b.claimed_by ? 1 : 0) ||
      (state.skipped.get(keyOf(a)) || 0) - (state.skipped.get(keyOf(b)) || 0) || a.arrival - b.arrival);
}

// The claim on the query shown: sent when it changes and every 10 s while it stays (the lease is
// 30 s, so a closed page frees its query soon).
let claimed = null, claimedAt = 0;
function claimShown() {
  const q = state.current;
  const key = q ? keyOf(q) : null;
  if (key === claimed && (!key || performance.now() - claimedAt < 10000)) return;
  claimed = key;
  claimedAt = performance.now();
  const body = q ? { experiment_id: q.experiment_id, query_id: q.query_id } : { release: true };
  fetch("/api/claim", { method: "POST", headers: { "Content-Type": "application/json" },
                        body: JSON.stringify(body) }).catch(() => { claimed = null; });
}
setInterval(claimShown, 2000);

function renderQueue() {
  const n = state.queries.length;
  document.title = n ? "(" + n + ") ARL rating" : "ARL rating";
  $("queue-count").textContent = n;
  $("queue-empty").style.display = n ? "none" : "";
  const ol = $("queue");
  ol.textContent = "";
  for (const q of ordered()) {
    const li = document.createElement("li");
    li.dataset.query = keyOf(q);
    if (state.current && keyOf(q) === keyOf(state.current)) li.className = "current";
    li.innerHTML = "<div>Query " + q.query_id + " · episode " + q.episode_id + "</div>" +
        '<div class="sub">' + esc(q.experiment_id) + " · iteration " + q.iteration +
        (state.skipped.get(keyOf(q)) ? " · skipped" : "") +
        (q.claimed_by ? " · " + esc(q.claimed_by) + " is looking at it" : "") + "</div>";
    li.onclick = () => show(q);
    ol.appendChild(li);
  }
}

function chooseCurrent() {
  if (state.amending) return;  // the correction keeps the bar until it is sent or cancelled
  if (state.current && state.queries.some((q) => keyOf(q) === keyOf(state.current))) {
    // Still pending: keep it (its data may have been refreshed), unless another expert claimed
    // it first while this expert has not started on it and another query waits unclaimed.
    state.current = state.queries.find((q) => keyOf(q) === keyOf(state.current));
    const free = ordered()[0];
    if (state.current.claimed_by && state.value == null && free && !free.claimed_by) show(free);
    claimShown();
    return;
  }
  // The query shown was answered: by another expert, say who (ours is acknowledged in onAck).
  const gone = state.current;
  if (gone && !(state.submitting && state.submitting.key === keyOf(gone))) {
    const a = state.answered.find((x) => x.experiment_id === gone.experiment_id && x.query_id === gone.query_id);
    if (a && a.by !== state.expert) {
      showAck("elsewhere", "Query " + gone.query_id + " was rated by " + a.by + " meanwhile; nothing of yours was sent.", "rated-elsewhere");
    } else if (!a && !state.history.some((h) => h.ok && keyOf(h.q) === keyOf(gone))) {
      showAck("elsewhere", "Query " + gone.query_id + " is no longer pending (answered elsewhere, or withdrawn).", "gone");
    }
  }
  const next = ordered()[0];
  if (next) show(next); else showNothing();
  claimShown();
}

function show(q) {
  const same = state.current && keyOf(state.current) === keyOf(q);
  if (!same) {
    state.anchorShown = null;
    $("anchor-banner").classList.add("hidden");
    state.demoShown = null;
    if (!state.demo || state.demo.finished) $("demo-banner").classList.add("hidden");
  }
  state.current = q;
  if (q.trajectory.frame_count > 0) state.seen.set(keyOf(q), q);
  if (!same) {
    // The expert's time counts from the first showing, across skips.
    if (!state.firstShown.has(keyOf(q))) state.firstShown.set(keyOf(q), performance.now());
    state.shownAt = state.firstShown.get(keyOf(q));
    state.value = null;
    state.typed = "";
    state.revealed = false;
    state.surpriseArmed = null;
    viewer.load(q);
    drawOutcome(q);
    setupBar(q);
    renderValue();
    renderPrediction();
    renderAnchors();
  }
  $("work").classList.remove("idle");
  const c = $("current");
  c.dataset.queryId = q.query_id;
  c.dataset.experimentId = q.experiment_id;
  c.textContent = "Query " + q.query_id + " — episode " + q.episode_id + ", iteration " + q.iteration;
  $("waiting").textContent = q.experiment_id + " · " + taskName(q);
  renderQueue();
}

function showNothing() {
  state.current = null;
  $("work").classList.add("idle");
  $("current").dataset.queryId = "";
  $("current").textContent = "Nothing to rate";
  $("waiting").textContent = "";
  viewer.load(null);
}

function taskName(q) {
  return q.scene.title || q.scene.kind;
}

// ---------- the rating bar ----------
function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}
function steps(q) {
  const range = q.scale_max - q.scale_min;
  return { fine: niceStep(range / 200), coarse: niceStep(range / 20) };
}
function fmt(v) {
  const a = Math.abs(v);
  return a >= 100 ? v.toFixed(0) : a >= 1 ? String(+v.toFixed(2)) : String(+v.toPrecision(3));
}

// Blind, then reveal: the model's prediction is shown after the rating, or before it when the
// expert asks for it (and that choice is recorded with the rating).
function predictionVisible() { return $("show-prediction").checked || state.revealed; }
function renderPrediction(rated) {
  const q = state.current, el = $("prediction"), bar = $("bar");
  const p = q && q.prediction;
  if (!p || !(predictionVisible() || rated != null)) {
    el.classList.add("hidden"); bar.classList.remove("predicted"); return;
  }
  const span = q.scale_max - q.scale_min;
  const lo = Math.max(0, (p.mean - p.std - q.scale_min) / span), hi = Math.min(1, (p.mean + p.std - q.scale_min) / span);
  const band = $("bar-band");
  band.style.top = (100 - 100 * hi) + "%";
  band.style.height = Math.max(0, 100 * (hi - lo)) + "%";
  bar.classList.toggle("predicted", hi > lo);
  el.classList.remove("hidden");
  el.textContent = "Model: " + fmt(p.mean) + " ± " + fmt(p.std) +
      (rated != null ? " · you rated " + fmt(rated) + " (" + (Math.abs(rated - p.mean) / p.std).toFixed(1) + " σ away)" : "");
}
$("show-prediction").checked = localStorage.getItem("arl-show-prediction") === "1";
$("show-prediction").onchange = () => {
  localStorage.setItem("arl-show-prediction", $("show-prediction").checked ? "1" : "0");
  renderPrediction();
};

function setupBar(q) {
  const bar = $("bar");
  bar.setAttribute("aria-valuemin", q.scale_min);
  bar.setAttribute("aria-valuemax", q.scale_max);
  const marks = $("marks");
  marks.textContent = "";
  const k = 10;
  for (let i = 0; i <= k; ++i) {
    const v = q.scale_min + (q.scale_max - q.scale_min) * i / k;
    const d = document.createElement("div");
    d.style.top = (100 - 100 * i / k) + "%";
    d.textContent = fmt(v);
    marks.appendChild(d);
  }
}

function setValue(v, fromTyping) {
  const q = state.current;
  if (!q) return;
  state.value = v;
  if (!fromTyping) { state.typed = v == null ? "" : fmt(v); state.fresh = true; }
  renderValue();
}

function renderValue() {
  const q = state.current;
  const bar = $("bar"), input = $("value"), note = $("value-note");
  if (!q || state.value == null || !isFinite(state.value)) {
    bar.classList.remove("set");
    bar.setAttribute("aria-valuenow", "");
    $("bar-fill").style.height = "0";
    input.value = state.typed;
    input.classList.toggle("out", state.typed !== "" && state.typed !== "-");
    note.textContent = state.typed !== "" && state.typed !== "-" ? "not a number" : "";
    return;
  }
  const f = (state.value - q.scale_min) / (q.scale_max - q.scale_min);
  const clamped = Math.min(1, Math.max(0, f));
  bar.classList.add("set");
  bar.setAttribute("aria-valuenow", state.value);
  $("bar-fill").style.height = (100 * clamped) + "%";
  $("bar-handle").style.top = (100 - 100 * clamped) + "%";
  input.value = state.typed;
  const out = f < 0 || f > 1;
  input.classList.toggle("out", out);
  note.textContent = out ? "outside the scale " + fmt(q.scale_min) + " … " + fmt(q.scale_max) : "";
}

function nudge(delta) {
  const q = state.current;
  if (!q) return;
  const base = state.value == null ? (q.scale_min + q.scale_max) / 2 : state.value;
  const step = Math.abs(delta);
  // Land on the step grid, so that repeated steps give round numbers.
  let v = Math.round((base + delta) / step) * step;
  v = Math.min(q.scale_max, Math.max(q.scale_min, v));
  setValue(+v.toPrecision(12), false);
}

function barPointer(e) {
  const q = state.current;
  if (!q) return;
  const r = $("bar").getBoundingClientRect();
  const f = 1 - Math.min(1, Math.max(0, (e.clientY - r.top) / r.height));
  const { fine } = steps(q);
  const v = Math.round((q.scale_min + f * (q.scale_max - q.scale_min)) / fine) * fine;
  setValue(+Math.min(q.scale_max, Math.max(q.scale_min, v)).toPrecision(12), false);
}
$("bar").addEventListener("pointerdown", (e) => {
  $("bar").setPointerCapture(e.pointerId);
  barPointer(e);
});
$("bar").addEventListener("pointermove", (e) => {
  if ($("bar").hasPointerCapture(e.pointerId)) barPointer(e);
});

function typeChar(ch) {
  if (ch === "Backspace") state.typed = state.typed.slice(0, -1);
  else if (state.typed.length < 24) state.typed += ch;
  const v = state.typed === "" || state.typed === "-" ? null : Number(state.typed);
  state.value = v != null && isFinite(v) ? v : null;
  renderValue();
}

// ---------- submit, skip, acks ----------
async function submit(cantJudge) {
  const q = state.current;
  if (!q) return;
  if (state.amending) return sendAmend(cantJudge);
  if (!cantJudge && state.value == null) { showAck("refused", "Set a value first (type it, or use ↑ ↓ / the bar)."); return; }
  if (state.submitting) return;
  const key = keyOf(q);
  // A large surprise (|rating - mu| > 3 sigma) asks the expert to look again before it counts;
  // the prediction is then visible, and the record says so.
  const p = q.prediction;
  const inScale = state.value >= q.scale_min && state.value <= q.scale_max;  // else refused anyway
  if (!cantJudge && p && p.std > 0 && inScale && Math.abs(state.value - p.mean) > 3 * p.std &&
      state.surpriseArmed !== key + " " + state.value) {
    state.revealed = true;
    state.surpriseArmed = key + " " + state.value;
    renderPrediction();
    showAck("surprise", "Look again? " + fmt(state.value) + " is " + (Math.abs(state.value - p.mean) / p.std).toFixed(1) +
        " σ from the model's prediction " + fmt(p.mean) + " ± " + fmt(p.std) +
        ". Enter submits it as it is; or change the value.", "surprise");
    return;
  }
  const body = {
    experiment_id: q.experiment_id, query_id: q.query_id,
    expert_ms: performance.now() - state.shownAt, prediction_visible: predictionVisible(),
  };
  if (cantJudge) body.cant_judge = true; else body.rating = state.value;
  state.submitting = { key, t0: performance.now(), rating: state.value, query: q, cantJudge };
  showAck("sending", (cantJudge ? "Sending \u201ccan't judge\u201d" : "Sending " + fmt(state.value)) + " for query " + q.query_id + "…");
  let res, data;
  try {
    res = await fetch("/api/rate", { method: "POST", headers: { "Content-Type": "application/json" },
                                    body: JSON.stringify(body) });
    data = await res.json();
  } catch (err) {
    state.submitting = null;
    showAck("refused", "Not sent: the link to arl-expert is down (" + err + "). Try again.");
    return;
  }
  if (!res.ok) {
    state.submitting = null;
    showAck("refused", "Refused: " + data.error + ".");
    addHistory(q, cantJudge ? null : body.rating, false, data.error);
  }
  // Accepted for sending: the RatingAck arrives on the event stream.
}

function onAck(a) {
  const s = state.submitting;
  if (!s || s.key !== a.experiment_id + "/" + a.query_id) return;
  const rtt = performance.now() - s.t0;
  state.lastLatency = rtt;
  bench.ack.push(rtt);
  state.submitting = null;
  setHealth(true);
  if (a.amendment) return onCorrectionAck(a, s, rtt);
  const words = a.accepted && a.cant_judge
      ? "Can't judge: recorded for query " + a.query_id + "; episode " + s.query.episode_id + " will not be asked again"
      : a.accepted
      ? "Accepted: " + fmt(a.rating) + " stored for query " + a.query_id + " (episode " + s.query.episode_id + ")"
      : "Not kept (" + a.words + "): " + a.reason;
  showAck(a.accepted ? "accepted" : "refused", words + " · round trip " + rtt.toFixed(0) + " ms",
          a.accepted ? (a.cant_judge ? "cant-judge" : "accepted") : a.words);
  addHistory(s.query, a.rating, a.accepted, a.accepted ? "" : a.words);
  if (a.accepted && !a.cant_judge) state.rated.push({ q: s.query, rating: a.rating });
  // Reveal: what the model expected, next to what was rated (until the next query is drawn).
  if (a.accepted && !a.cant_judge && s.query.prediction) {
    const p = s.query.prediction;
    $("ack").textContent += " · the model predicted " + fmt(p.mean) + " ± " + fmt(p.std);
    // A large surprise, after the fact: one key to correct it.
    if (p.std > 0 && Math.abs(a.rating - p.mean) > 3 * p.std) {
      $("ack").textContent += " · " + (Math.abs(a.rating - p.mean) / p.std).toFixed(1) + " σ away: look again?";
    }
  }
  if (a.accepted) $("ack").textContent += " · a amend, u undo";
}

// ---------- amend / undo ----------
// A correction is a new version of the rating naming the one it replaces; the reward service
// uses it from its next iteration and the record keeps both. Undo takes the rating back (the
// learner may ask about the episode again).
function latestOwn() { return state.own.find((h) => !h.versions[h.versions.length - 1].withdrawn); }
function ownKey(h) { return h.experiment_id + "/" + h.query_id; }
function queryOf(h) {
  return state.seen.get(ownKey(h)) || {
    experiment_id: h.experiment_id, query_id: h.query_id, episode_id: h.episode_id, iteration: h.iteration,
    scale_min: h.scale_min, scale_max: h.scale_max, outcome: [], prediction: null, scene: { kind: "unknown" },
    trajectory: { duration: 0, frame_count: 0, joint_count: 0, joint_angles: [], end_effector: [] },
  };
}
function versionWords(v) { return v.withdrawn ? "withdrawn" : v.cant_judge ? "can't judge" : fmt(v.rating); }
function startAmend(entry) {
  if (state.submitting) return;
  entry = entry || latestOwn();
  if (!entry) { showAck("refused", "Nothing to amend: no rating of yours stands."); return; }
  const now = entry.versions[entry.versions.length - 1];
  if (now.withdrawn) { showAck("refused", "Your rating of query " + entry.query_id + " was taken back; it cannot be amended."); return; }
  state.amending = { entry };
  state.current = null;
  show(queryOf(entry));
  if (now.rating != null) setValue(now.rating, false);
  const b = $("amend-banner");
  b.classList.remove("hidden");
  b.textContent = "Amending your rating of query " + entry.query_id + " (episode " + entry.episode_id + "), now " +
      versionWords(now) + " (version " + entry.versions.length + "): set the new value, Enter sends the amendment, " +
      "c makes it can't judge, Esc cancels.";
  $("submit").textContent = "Amend ⏎";
  $("current").textContent = "Amending query " + entry.query_id + " — episode " + entry.episode_id + ", iteration " + entry.iteration;
  showAck("sending", "Amend mode: the learner uses the correction from its next iteration.", "amending");
}
function endAmend() {
  if (!state.amending) return;
  state.amending = null;
  $("amend-banner").classList.add("hidden");
  $("submit").textContent = "Submit ⏎";
  state.current = null;
  chooseCurrent();
}
async function correct(url, body, what, h) {
  state.submitting = { key: ownKey(h), t0: performance.now(), query: queryOf(h), correction: true };
  showAck("sending", what + "…");
  let res, data;
  try {
    res = await fetch(url, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
    data = await res.json();
  } catch (err) {
    state.submitting = null;
    showAck("refused", "Not sent: the link to arl-expert is down (" + err + "). Try again.");
    return null;
  }
  if (!res.ok) {
    state.submitting = null;
    showAck("refused", "Refused: " + data.error + ".", "refused");
    return null;
  }
  // No re-announcement brings a correction back: if its ack does not come, say so, and let the
  // expert send it again (a copy that arrives after all is stored once).
  const sent = state.submitting;
  setTimeout(() => {
    if (state.submitting !== sent) return;
    state.submitting = null;
    showAck("refused", "No answer from the reward service about query " + h.query_id +
            " yet (restarting?); send it again in a moment.", "no-answer");
  }, 8000);
  return data;
}
async function sendAmend(cantJudge) {
  const h = state.amending.entry;
  if (!cantJudge && state.value == null) { showAck("refused", "Set the new value first."); return; }
  const body = { experiment_id: h.experiment_id, query_id: h.query_id };
  if (cantJudge) body.cant_judge = true; else body.rating = state.value;
  await correct("/api/amend", body, "Sending the amendment of query " + h.query_id +
                " to " + (cantJudge ? "can't judge" : fmt(state.value)), h);
}
async function undo() {
  if (state.submitting) return;
  const h = latestOwn();
  if (!h) { showAck("refused", "Nothing to undo: no rating of yours stands."); return; }
  const data = await correct("/api/undo", {}, "Taking back your rating of query " + h.query_id, h);
  // The server undoes the latest rating it knows of: normally the same one.
  if (data && state.submitting) state.submitting.key = data.experiment_id + "/" + data.query_id;
}
function onCorrectionAck(a, s, rtt) {
  const ok = a.accepted;
  const text = !ok ? "Not changed (" + a.words + "): " + a.reason
      : a.withdraw ? "Undone: your rating of query " + a.query_id + " is withdrawn (version " + a.version +
                     "); the learner may ask about episode " + s.query.episode_id + " again"
      : "Amended: query " + a.query_id + " is now " + (a.cant_judge ? "can't judge" : fmt(a.rating)) +
        " (version " + a.version + "); the model uses it from its next iteration";
  showAck(ok ? "accepted" : "refused", text + " · round trip " + rtt.toFixed(0) + " ms",
          ok ? (a.withdraw ? "withdrawn" : "amended") : a.words);
  if (ok) {
    // The calibration anchors follow the correction.
    state.rated = state.rated.filter((r) => keyOf(r.q) !== keyOf(s.query));
    if (!a.withdraw && !a.cant_judge) state.rated.push({ q: s.query, rating: a.rating });
    renderAnchors();
  }
  if (state.amending) {
    const keep = $("ack").className, verdict = $("ack").dataset.verdict, words = $("ack").textContent;
    endAmend();
    showAck(keep.replace("ack ", ""), words, verdict);
  }
}
function renderHistory() {
  const ol = $("history");
  ol.textContent = "";
  for (const h of state.own.slice(0, 30)) {
    const li = document.createElement("li");
    const now = h.versions[h.versions.length - 1];
    li.className = now.withdrawn ? "withdrawn" : h.versions.length > 1 ? "amended" : "";
    li.dataset.query = ownKey(h);
    li.innerHTML = "Query " + h.query_id + ": <b>" + h.versions.map((v) => esc(versionWords(v))).join(" → ") + "</b>" +
        (now.withdrawn ? " (undone)" : h.versions.length > 1 ? " (amended)" : "") +
        '<div class="sub">episode ' + h.episode_id + " · iteration " + h.iteration +
        (now.withdrawn ? "" : ' · <a href="#" class="amend">amend</a>') + "</div>";
    const link = li.querySelector("a.amend");
    if (link) link.onclick = (e) => { e.preventDefault(); startAmend(h); };
    ol.appendChild(li);
  }
  for (const h of state.history.filter((x) => !x.ok).slice(0, 10)) {
    const li = document.createElement("li");
    li.className = "refused";
    li.innerHTML = "Query " + h.q.query_id + ": <b>" + (h.rating == null ? "can't judge" : esc(fmt(h.rating))) + "</b> — " +
        esc(h.why) + '<div class="sub">episode ' + h.q.episode_id + " · iteration " + h.q.iteration + "</div>";
    ol.appendChild(li);
  }
}

function showAck(kind, text, verdict) {
  const el = $("ack");
  el.className = "ack " + kind;
  el.dataset.verdict = verdict || kind;
  el.textContent = text;
}

// ---------- emergency stop ----------
async function emergencyStop() {
  showAck("refused", "EMERGENCY STOP: sending…", "estop");
  try {
    const res = await fetch("/api/estop", { method: "POST", headers: { "Content-Type": "application/json" },
                                            body: JSON.stringify({ reason: "pressed on the page by " + state.expert }) });
    const data = await res.json();
    showAck("refused", "EMERGENCY STOP sent: heard by " + data.bridges + " robot bridge(s) on the domain" +
            (data.bridges ? "; restart the bridge to move again" : " (no robot is connected)"), "estop");
  } catch (err) {
    showAck("refused", "EMERGENCY STOP NOT SENT (" + err + "): use `arl estop` or the robot's own stop", "estop");
  }
}

function addHistory(q, rating, ok, why) {
  state.history.unshift({ q, rating, ok, why });
  renderHistory();  // accepted ones come from the server's history (with their versions)
}

function skip() {
  const q = state.current;
  if (!q || state.amending) return;
  state.skipped.set(keyOf(q), (state.skipped.get(keyOf(q)) || 0) + 1);
  const next = ordered().find((x) => keyOf(x) !== keyOf(q));
  showAck("sending", "Skipped query " + q.query_id + (next ? "; it stays in the queue." : "; it is the only one, so it stays shown."));
  if (next) show(next); else renderQueue();
}

// ---------- the rollout viewer ----------
const viewer = (() => {
  const cv = $("viewer"), ctx = cv.getContext("2d");
  let q = null, frame = 0, playing = true, last = 0, acc = 0;
  let drawn = null;  // the world geometry last drawn (chains, tracks, objects by name; markers and
                     // paths also where on the canvas, in canvas pixels), for tests
  const frames = () => (q ? q.trajectory.frame_count : 0);
  const dt = () => (q && frames() > 1 ? q.trajectory.duration / (frames() - 1) : 0.02);

  function load(query) {
    q = query; frame = 0; acc = 0; playing = true;
    $("scrub").max = Math.max(0, frames() - 1);
    legend();
    draw();
    controls();
  }
  function controls() {
    $("play").innerHTML = playing
        ? '<svg width="14" height="14" viewBox="0 0 14 14"><rect x="2" y="2" width="3.5" height="10"/><rect x="8.5" y="2" width="3.5" height="10"/></svg>'
        : '<svg width="14" height="14" viewBox="0 0 14 14"><path d="M3 2v10l9-5z"/></svg>';
    $("scrub").value = frame;
    const n = frames();
    $("frame").textContent = n ? "frame " + (frame + 1) + "/" + n + " · " + (frame * dt()).toFixed(2) + " s" : "";
  }
  function tick(t) {
    const elapsed = last ? (t - last) / 1000 : 0;
    last = t;
    if (q && playing && frames() > 1) {
      acc += elapsed * Number($("speed").value);
      while (acc >= dt()) {
        acc -= dt();
        if (frame < frames() - 1) ++frame;
        else if ($("loop").checked) frame = 0;
        else { playing = false; break; }
      }
      draw(); controls();
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);

  // World -> canvas with equal scales, fitted to every point that will be drawn; `below` pixels
  // at the bottom are kept free (the time line).
  function fit(points, below) {
    below = below || 0;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const [x, y] of points) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
    if (!isFinite(x0)) { x0 = -1; x1 = 1; y0 = -1; y1 = 1; }
    const pad = 0.08 * Math.max(x1 - x0, y1 - y0, 1e-6);
    x0 -= pad; x1 += pad; y0 -= pad; y1 += pad;
    const h = cv.height - below;
    const s = Math.min((cv.width - 20) / (x1 - x0), (h - 20) / (y1 - y0));
    const ox = (cv.width - s * (x1 + x0)) / 2, oy = (h + s * (y1 + y0)) / 2;
    const T = ([x, y]) => [ox + s * x, oy - s * y];
    T.scale = s;
    return T;
  }
  const ee = (i) => [q.trajectory.end_effector[2 * i], q.trajectory.end_effector[2 * i + 1]];
  function path(T, from, to, colour, width, dash) {
    line(T, Array.from({ length: to - from + 1 }, (_, k) => ee(from + k)), colour, width, dash);
  }
  function line(T, pts, colour, width, dash) {
    ctx.beginPath();
    pts.forEach((p, i) => { const [x, y] = T(p); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
    ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.setLineDash(dash || []); ctx.stroke(); ctx.setLineDash([]);
  }
  function marker(T, p, colour, label, shape, radius) {
    const [x, y] = T(p);
    ctx.strokeStyle = colour; ctx.fillStyle = colour; ctx.lineWidth = 2.5;
    ctx.beginPath();
    if (shape === "cross") { ctx.moveTo(x - 7, y - 7); ctx.lineTo(x + 7, y + 7); ctx.moveTo(x + 7, y - 7); ctx.lineTo(x - 7, y + 7); ctx.stroke(); }
    else if (shape === "ring") { ctx.arc(x, y, radius > 0 ? Math.max(4, radius * T.scale) : 7, 0, 2 * Math.PI); ctx.stroke(); }
    else { ctx.arc(x, y, 4, 0, 2 * Math.PI); ctx.fill(); }
    ctx.font = "12px system-ui, sans-serif";
    ctx.fillText(label, x + 10, y - 8);
  }
  function draw() {
    ctx.clearRect(0, 0, cv.width, cv.height);
    drawn = null;
    if (!q) { empty("Nothing to rate: waiting for the learner's next query."); return; }
    const n = frames();
    if (n && q.scene && q.scene.markers) return drawScene();
    if (n && q.trajectory.end_effector.length >= 2 * n) return drawGeneric();
    empty("This task sends no trajectory: judge it by its outcome below.");
  }
  function empty(text) {
    ctx.fillStyle = "#69727d"; ctx.font = "14px system-ui, sans-serif"; ctx.textAlign = "center";
    ctx.fillText(text, cv.width / 2, cv.height / 2); ctx.textAlign = "left";
  }
  // Any task's scene (sim/scene.h, serialized by query_view.cc), in world units: the page knows
  // primitives, not tasks. Fixed things carry one row, moving ones one row per frame.
  const DEFAULT_COLOUR = { marker: "#cf222e", track: "#1f6feb", chain: "#3b4450", path: "#9aa4ae", object: "#9a6700", force: "#cf222e" };
  const rowAt = (rows, i) => rows[Math.min(i, rows.length - 1)];
  const halfOf = (o) => (o.shape === "box" ? o.half_size : [o.radius, o.radius]);
  function drawScene() {
    const s = q.scene, n = frames(), t = frame * dt();
    const pts = [];
    for (const m of s.markers) { pts.push(m.at); if (m.radius > 0) pts.push([m.at[0] - m.radius, m.at[1] - m.radius], [m.at[0] + m.radius, m.at[1] + m.radius]); }
    for (const k of s.tracks) for (const p of k.positions) pts.push(p);
    for (const c of s.chains) for (const f of c.joints) for (const p of f) pts.push(p);
    for (const p of s.paths) for (const x of p.points) pts.push(x);
    for (const o of s.objects) {
      const [hx, hy] = halfOf(o);
      for (const [x, y] of o.centres) pts.push([x - hx, y - hy], [x + hx, y + hy]);
    }
    const timed = s.markers.filter((m) => m.time >= 0);
    const timeline = s.duration > 0 && (s.phases.length > 0 || timed.length > 0 || s.forces.length > 0);
    const T = fit(pts, timeline ? 24 : 0), scale = T.scale;
    if (scale < cv.width) grid(T);  // a unit grid only where a unit fits on the canvas
    drawn = { frame, chains: {}, tracks: {}, objects: {}, markers: {}, paths: {} };
    for (const p of s.paths) {
      const colour = p.colour || DEFAULT_COLOUR.path;
      drawn.paths[p.name] = { points: p.points, canvas: p.points.map(T) };
      line(T, p.points, colour, 1.5, p.dashed ? [3, 4] : []);
      if (p.label && p.points.length) {
        const [x, y] = T(p.points[p.points.length - 1]);
        ctx.fillStyle = colour; ctx.font = "12px system-ui, sans-serif";
        ctx.fillText(p.label, x + 6, y + 4);
      }
    }
    // Every track's whole path faint, and the part travelled so far.
    for (const k of s.tracks) {
      const colour = k.colour || DEFAULT_COLOUR.track;
      ctx.globalAlpha = 0.25; line(T, k.positions, colour, 2, [4, 4]); ctx.globalAlpha = 1;
      if (k.trail) line(T, k.positions.slice(0, frame + 1), colour, 2.5);
      drawn.tracks[k.name] = rowAt(k.positions, frame);
    }
    for (const o of s.objects) {
      const colour = o.colour || DEFAULT_COLOUR.object;
      if (o.path && o.centres.length > 1) {
        ctx.globalAlpha = 0.25; line(T, o.centres, DEFAULT_COLOUR.track, 2, [4, 4]); ctx.globalAlpha = 1;
      }
      const c = rowAt(o.centres, frame), [cx, cy] = T(c), [hx, hy] = halfOf(o);
      drawn.objects[o.label] = c;
      ctx.beginPath();
      if (o.shape === "box") ctx.rect(cx - hx * scale, cy - hy * scale, 2 * hx * scale, 2 * hy * scale);
      else ctx.arc(cx, cy, o.radius * scale, 0, 2 * Math.PI);
      if (o.filled) { ctx.globalAlpha = o.fill_opacity; ctx.fillStyle = colour; ctx.fill(); ctx.globalAlpha = 1; }
      if (!o.filled || o.fill_opacity < 1) { ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.stroke(); }
    }
    for (const m of s.markers) {
      marker(T, m.at, m.colour || DEFAULT_COLOUR.marker, m.label, m.shape, m.radius);
      drawn.markers[m.label] = { at: m.at, canvas: T(m.at), radius: m.radius > 0 ? Math.max(4, m.radius * scale) : 7 };
    }
    // The chains at the current frame, in the scene's order (what stands behind comes first).
    for (const c of s.chains) {
      if (!c.joints.length) continue;
      const colour = c.colour || DEFAULT_COLOUR.chain, P0 = rowAt(c.joints, frame), P = P0.map(T);
      drawn.chains[c.name] = P0;
      const width = c.width > 0 ? Math.max(3, c.width * scale) : 6;
      ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.lineCap = "round"; ctx.globalAlpha = 0.9;
      ctx.beginPath(); P.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y))); ctx.stroke();
      ctx.globalAlpha = 1;
      ctx.fillStyle = "#fff"; ctx.strokeStyle = colour; ctx.lineWidth = width > 4 ? 2 : 1.5;
      const r = width > 4 ? 4 : 2.5;
      for (const [x, y] of P.slice(0, -1)) { ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke(); }
    }
    // Outcome values where they act: strong in the window the outcome measures, faint before it.
    const values = s.forces.map((f) => Math.max(0, q.outcome[f.outcome_index] || 0));
    const fmax = Math.max(...values, 1e-9);
    s.forces.forEach((f, i) => {
      if (!f.at.length) return;
      const [x, y] = T(rowAt(f.at, frame));
      ctx.globalAlpha = t >= f.from_time - 1e-9 ? 0.85 : 0.25;
      ctx.fillStyle = f.colour || DEFAULT_COLOUR.force;
      ctx.beginPath(); ctx.arc(x, y, 3 + 11 * Math.sqrt(values[i] / fmax), 0, 2 * Math.PI); ctx.fill();
      ctx.globalAlpha = 1;
    });
    // The moving bodies on top, at the current frame.
    for (const k of s.tracks) {
      const [x, y] = T(rowAt(k.positions, frame));
      ctx.fillStyle = k.colour || DEFAULT_COLOUR.track; ctx.beginPath(); ctx.arc(x, y, 5.5, 0, 2 * Math.PI); ctx.fill();
    }
    // The forces in numbers, in a corner (where they act they may coincide on screen).
    if (s.forces.length) {
      const from = Math.min(...s.forces.map((f) => f.from_time)), inWindow = t >= from - 1e-9;
      const colourOf = (f) => { const c = s.chains.find((x) => x.name === f.name); return c && c.colour ? c.colour : f.colour || DEFAULT_COLOUR.force; };
      ctx.font = "12px system-ui, sans-serif"; ctx.textAlign = "right";
      ctx.fillStyle = inWindow ? "#1d232b" : "#9aa4ae";
      ctx.fillText(s.forces_heading + (inWindow ? "" : " (from t = " + from.toFixed(1) + " s)"), cv.width - 10, 36);
      s.forces.slice().sort((a, b) => a.outcome_index - b.outcome_index).forEach((f, i) => {
        ctx.fillStyle = colourOf(f);
        ctx.fillText(f.name + "  " + (q.outcome[f.outcome_index] || 0).toFixed(2) + " " + f.unit, cv.width - 10, 52 + 15 * i);
      });
      ctx.textAlign = "left";
    }
    // What is happening: the task's caption of the frame, else the phase it is in.
    let caption = s.captions.length === n ? s.captions[frame] : "";
    if (!caption) for (const [name, from] of s.phases) if (t >= from - 1e-9) caption = name;
    if (caption) { ctx.fillStyle = "#1d232b"; ctx.font = "13px system-ui, sans-serif"; ctx.fillText(caption, 10, 18); }
    // The axes' names.
    if (s.x_axis || s.y_axis) {
      ctx.fillStyle = "#9aa4ae"; ctx.font = "11px system-ui, sans-serif"; ctx.textAlign = "right";
      // Bottom right, above the time line: the top holds the caption and the forces.
      ctx.fillText("→ " + s.x_axis + "   ↑ " + s.y_axis, cv.width - 10, cv.height - (timeline ? 30 : 8)); ctx.textAlign = "left";
    }
    if (timeline) timeLine(s, t);
  }
  // The time line under the scene: the phases, the times the markers are due, the windows of
  // the forces and where the frame shown is.
  function timeLine(s, t) {
    const y = cv.height - 12, x0 = 10, x1 = cv.width - 10, X = (v) => x0 + Math.min(1, Math.max(0, v / s.duration)) * (x1 - x0);
    ctx.strokeStyle = "#d5dae0"; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(x0, y); ctx.lineTo(x1, y); ctx.stroke();
    for (const f of s.forces.slice(0, 1)) {
      ctx.globalAlpha = 0.3; ctx.strokeStyle = f.colour || DEFAULT_COLOUR.force; ctx.lineWidth = 6;
      ctx.beginPath(); ctx.moveTo(X(f.from_time), y); ctx.lineTo(x1, y); ctx.stroke(); ctx.globalAlpha = 1;
    }
    ctx.font = "10px system-ui, sans-serif"; ctx.fillStyle = "#69727d"; ctx.strokeStyle = "#9aa4ae"; ctx.lineWidth = 1;
    for (const [name, from] of s.phases) {
      const x = X(from);
      ctx.beginPath(); ctx.moveTo(x, y - 5); ctx.lineTo(x, y + 5); ctx.stroke();
      ctx.fillText(name, x + 3, y - 4);
    }
    for (const m of s.markers) {
      if (m.time < 0) continue;
      const x = X(m.time);
      ctx.fillStyle = m.colour || DEFAULT_COLOUR.marker;
      ctx.beginPath(); ctx.moveTo(x, y - 1); ctx.lineTo(x - 4, y + 7); ctx.lineTo(x + 4, y + 7); ctx.closePath(); ctx.fill();
    }
    ctx.fillStyle = "#1d232b"; ctx.fillRect(X(t) - 1, y - 6, 2, 12);
  }
  function drawGeneric() {
    const n = frames(), pts = [];
    for (let i = 0; i < n; ++i) pts.push(ee(i));
    const T = fit(pts);
    grid(T);
    path(T, 0, n - 1, "rgba(31,111,235,0.25)", 2, [4, 4]);
    path(T, 0, frame, "#1f6feb", 2.5);
    const [x, y] = T(ee(frame));
    ctx.fillStyle = "#1f6feb"; ctx.beginPath(); ctx.arc(x, y, 6, 0, 2 * Math.PI); ctx.fill();
  }
  // A light unit grid with the axes, so that distances can be read.
  function grid(T) {
    const [ax, ay] = T([0, 0]), [bx] = T([1, 0]);
    const unit = Math.abs(bx - ax);
    if (unit < 4) return;
    const step = unit < 25 ? unit * 5 : unit < 60 ? unit : unit / 2;
    ctx.strokeStyle = "#eef0f3"; ctx.lineWidth = 1;
    for (let x = ax % step; x < cv.width; x += step) { ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, cv.height); ctx.stroke(); }
    for (let y = ay % step; y < cv.height; y += step) { ctx.beginPath(); ctx.moveTo(0, y); ctx.lineTo(cv.width, y); ctx.stroke(); }
    ctx.strokeStyle = "#d5dae0";
    ctx.beginPath(); ctx.moveTo(0, ay); ctx.lineTo(cv.width, ay); ctx.moveTo(ax, 0); ctx.lineTo(ax, cv.height); ctx.stroke();
  }
  function legend() {
    const l = $("legend");
    if (!q) { l.innerHTML = ""; return; }
    const sc = q.scene;
    let items = sc.legend && sc.legend.length ? sc.legend : [];
    if (!items.length && sc.markers) {
      // No legend in the task's words: name the primitives.
      const seen = new Set(), add = (c, t) => { if (!seen.has(t)) { seen.add(t); items.push([c, t]); } };
      for (const c of sc.chains) add(c.colour || DEFAULT_COLOUR.chain, c.name);
      for (const k of sc.tracks) add(k.colour || DEFAULT_COLOUR.track, k.name);
      for (const m of sc.markers) add(m.colour || DEFAULT_COLOUR.marker, m.legend);
      for (const o of sc.objects) add(o.colour || DEFAULT_COLOUR.object, o.label);
      for (const f of sc.forces.slice(0, 1)) add(f.colour || DEFAULT_COLOUR.force, "force");
    }
    if (!items.length) items = [["#1f6feb", "path"]];
    l.innerHTML = items.map(([c, t]) => '<span><i style="background:' + c + '"></i>' + t + "</span>").join("");
  }
  return {
    load,
    toggle() { playing = !playing; if (playing && frame >= frames() - 1) frame = 0; controls(); },
    step(d) { if (!q) return; playing = false; frame = Math.min(frames() - 1, Math.max(0, frame + d)); draw(); controls(); },
    replay() { if (!q) return; frame = 0; acc = 0; playing = true; draw(); controls(); },
    seek(f) { if (!q) return; playing = false; frame = f; draw(); controls(); },
    shown() { return q; },
    drawn() { return drawn; },
  };
})();
window.arlViewer = viewer;  // lets a test see what the viewer draws

// ---------- demonstration on request ----------
// `d` asks for the episode shown (the query, or the calibration anchor in the viewer) to be
// re-executed by a worker with its own omega and seed (arl-expert asks arl-policy, which asks
// the worker; on a robot bridge the robot repeats the motion). The fresh trajectory plays in the
// viewer when it arrives; Esc returns to the query.
function showDemo(kind, text) {
  const b = $("demo-banner");
  b.classList.remove("hidden");
  b.dataset.state = kind;
  b.textContent = text;
}
function hideDemo() {
  if (!state.demoShown) {
    // A refusal or failure is put away too; one on its way keeps its banner.
    if (!state.demo || state.demo.finished) $("demo-banner").classList.add("hidden");
    return false;
  }
  state.demoShown = null;
  $("demo-banner").classList.add("hidden");
  viewer.load(state.anchorShown ? state.anchorShown.q : state.current);
  return true;
}
async function demonstrate() {
  const q = state.anchorShown ? state.anchorShown.q : state.current;
  if (!q) { showDemo("refused", "Nothing is shown to demonstrate."); return; }
  if (state.demo && !state.demo.finished) {
    showDemo(state.demo.kind || "requested", "A demonstration of episode " + state.demo.q.episode_id + " is on its way; wait for it.");
    return;
  }
  state.demo = { q, t0: performance.now(), request_id: null, seen: 0, finished: false, kind: "requested" };
  showDemo("requested", "Asking for a demonstration of episode " + q.episode_id + " (query " + q.query_id + ")…");
  let res, data;
  try {
    res = await fetch("/api/demonstrate", { method: "POST", headers: { "Content-Type": "application/json" },
                                            body: JSON.stringify({ experiment_id: q.experiment_id, query_id: q.query_id }) });
    data = await res.json();
  } catch (err) {
    state.demo.finished = true;
    showDemo("failed", "Demonstration not asked: the link to arl-expert is down (" + err + ").");
    return;
  }
  if (!res.ok) {
    state.demo.finished = true;
    showDemo("refused", "Demonstration refused: " + data.error + ".");
    return;
  }
  state.demo.request_id = data.request_id;
  // The answer may have come by the event stream before this reply (a refusal is immediate).
  onDemos(state.demos || []);
}
// Whether two trajectories are the same to the last bit (JSON carries doubles exactly).
function sameTrajectory(a, b) {
  if (!a || !b || a.frame_count !== b.frame_count || a.joint_count !== b.joint_count) return false;
  const eq = (x, y) => x.length === y.length && x.every((v, i) => v === y[i]);
  return eq(a.joint_angles, b.joint_angles) && eq(a.end_effector, b.end_effector);
}
function largestDeviation(a, b) {
  let m = 0;
  const n = Math.min(a.end_effector.length, b.end_effector.length);
  for (let i = 0; i + 1 < n; i += 2) {
    m = Math.max(m, Math.hypot(a.end_effector[i] - b.end_effector[i], a.end_effector[i + 1] - b.end_effector[i + 1]));
  }
  return m;
}
function onDemos(list) {
  const mine = state.demo;
  if (!mine || mine.request_id == null) return;
  const d = list.find((x) => x.request_id === mine.request_id);
  if (!d || d.sequence === mine.seen) return;
  mine.seen = d.sequence;
  mine.kind = d.state;
  const q = mine.q, what = "Demonstration of episode " + d.episode_id + " (query " + q.query_id + ")";
  if (d.state === "requested") return;
  if (d.state === "queued") { showDemo("queued", what + ": " + d.reason + "…"); return; }
  mine.finished = true;
  if (d.state !== "done") {
    showDemo(d.state, what + " " + (d.state === "refused" ? "refused" : "failed") + ": " + d.reason + ".");
    return;
  }
  const shown = Object.assign({}, q, { trajectory: d.trajectory, outcome: d.outcome.length ? d.outcome : q.outcome });
  const same = sameTrajectory(d.trajectory, q.trajectory);
  window.arlDemo = { request_id: d.request_id, episode_id: d.episode_id, worker_id: d.worker_id,
                     trajectory: d.trajectory, original: q.trajectory, identical: same };
  state.demoShown = { d, q: shown };
  viewer.load(shown);
  showDemo("done", what + ": re-executed on " + d.worker_id + " · " + d.trajectory.frame_count + " frames · " +
      (same ? "identical to the rollout shown" : "differs from the rollout shown by up to " +
       (+largestDeviation(d.trajectory, q.trajectory).toPrecision(3)) + " (end effector)") +
      " · round trip " + d.round_trip_ms.toFixed(0) + " ms. Press r to replay it, Esc to return to the query.");
}
$("demo-banner").onclick = hideDemo;

// ---------- the outcome vector ----------
function drawOutcome(q) {
  const svg = $("outcome");
  const o = q.outcome, n = o.length;
  const W = 560, rowH = Math.min(22, Math.max(12, 110 / Math.max(1, n)));
  const H = Math.max(40, n * rowH + 18);
  svg.setAttribute("height", H);
  // One axis for every query of the experiment seen so far, so that bars compare across queries.
  const r = state.outcomeRange[q.experiment_id] || { lo: 0, hi: 0 };
  r.lo = Math.min(r.lo, ...o); r.hi = Math.max(r.hi, ...o);
  state.outcomeRange[q.experiment_id] = r;
  const lo = r.lo, hi = r.hi;
  const span = hi - lo || 1;
  const x0 = Math.max(96, 8 + 6.6 * Math.max(0, ...(q.scene.outcome_names || []).map((t) => t.length))), x1 = W - 70;
  const X = (v) => x0 + (v - lo) / span * (x1 - x0);
  const given = q.scene.outcome_names || [];
  const names = given.length === n ? given : o.map((_, i) => "o" + (i + 1));
  let s = '<line x1="' + X(0) + '" y1="4" x2="' + X(0) + '" y2="' + (n * rowH + 6) + '" stroke="#9aa4ae"/>';
  o.forEach((v, i) => {
    const y = 6 + i * rowH, a = X(Math.min(0, v)), b = X(Math.max(0, v));
    s += '<text x="' + (x0 - 6) + '" y="' + (y + rowH * 0.7) + '" text-anchor="end" font-size="12" fill="#69727d">' + names[i] + "</text>";
    s += '<rect x="' + a + '" y="' + (y + 2) + '" width="' + Math.max(1, b - a) + '" height="' + (rowH - 5) + '" fill="#1f6feb" opacity="0.75" rx="2"/>';
    s += '<text x="' + (x1 + 6) + '" y="' + (y + rowH * 0.7) + '" font-size="12" font-family="monospace" fill="#1d232b">' + (+v.toPrecision(4)) + "</text>";
  });
  s += '<text x="' + x0 + '" y="' + (H - 2) + '" font-size="11" fill="#9aa4ae">' + (+lo.toPrecision(3)) + "</text>";
  s += '<text x="' + x1 + '" y="' + (H - 2) + '" font-size="11" fill="#9aa4ae" text-anchor="end">' + (+hi.toPrecision(3)) + "</text>";
  svg.innerHTML = s;
}

// ---------- calibration anchors ----------
// The two or three rollouts this expert already rated that lie nearest to the query in outcome
// space, with the ratings given, so that the scale stays steady over a long session.
function anchorsFor(q) {
  const d = (a, b) => Math.hypot(...a.map((v, i) => v - b[i]));
  return state.rated
      .filter((r) => r.q.experiment_id === q.experiment_id && r.q.outcome.length === q.outcome.length &&
              keyOf(r.q) !== keyOf(q))  // not itself (when amending it)
      .map((r) => ({ ...r, distance: d(r.q.outcome, q.outcome) }))
      .sort((a, b) => a.distance - b.distance)
      .slice(0, 3);
}
function renderAnchors() {
  const q = state.current, ol = $("anchors");
  ol.textContent = "";
  const list = q ? anchorsFor(q) : [];
  $("anchors-empty").style.display = list.length ? "none" : "";
  for (const a of list) {
    const li = document.createElement("li");
    li.dataset.query = a.q.query_id;
    li.innerHTML = "Query " + a.q.query_id + ": you rated <b>" + esc(fmt(a.rating)) + "</b>" +
        ' <span class="muted">· distance ' + (+a.distance.toPrecision(2)) + "</span>";
    li.onclick = () => showAnchor(a);
    ol.appendChild(li);
  }
}
function showAnchor(a) {
  state.anchorShown = a;
  viewer.load(a.q);
  const b = $("anchor-banner");
  b.classList.remove("hidden");
  b.textContent = "Viewing query " + a.q.query_id + " (episode " + a.q.episode_id + "), which you rated " +
      fmt(a.rating) + ". Click here or press Esc to return to query " + (state.current ? state.current.query_id : "") + ".";
}
function hideAnchor() {
  if (!state.anchorShown) return;
  state.anchorShown = null;
  $("anchor-banner").classList.add("hidden");
  viewer.load(state.current);
}
$("anchor-banner").onclick = hideAnchor;

// ---------- keyboard ----------
document.addEventListener("keydown", (e) => {
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const help = $("help");
  if (!help.classList.contains("hidden")) {
    if (e.key === "Escape" || e.key === "?") { help.classList.add("hidden"); e.preventDefault(); }
    return;
  }
  const q = state.current;
  const k = e.key;
  if (/^[0-9.\-]$/.test(k) || k === "Backspace") {
    if (!q) return;
    // A fresh value starts when the field shows a value set by the bar or the arrows.
    if (k !== "Backspace" && state.fresh) state.typed = "";
    state.fresh = false;
    typeChar(k); e.preventDefault(); return;
  }
  switch (k) {
    case "ArrowUp": case "ArrowDown":
      if (q) nudge((k === "ArrowUp" ? 1 : -1) * steps(q).fine); break;
    case "PageUp": case "PageDown":
      if (q) nudge((k === "PageUp" ? 1 : -1) * steps(q).coarse); break;
    case "Enter": submit(false); break;
    case "c": submit(true); break;
    case "s": skip(); break;
    case "a": startAmend(); break;
    case "u": undo(); break;
    case "d": demonstrate(); break;
    case "!": emergencyStop(); break;
    case " ": viewer.toggle(); break;
    case ",": viewer.step(-1); break;
    case ".": viewer.step(1); break;
    case "r": viewer.replay(); break;
    case "?": help.classList.remove("hidden"); break;
    case "Escape": if (!hideDemo()) { hideAnchor(); endAmend(); } $("value").blur(); break;
    default: return;  // let the browser have every other key
  }
  e.preventDefault();
});
$("value").addEventListener("input", () => {
  // Typed with the mouse in the field: keep the typed text, follow it with the bar.
  state.typed = $("value").value;
  const v = Number(state.typed);
  state.value = state.typed.trim() !== "" && isFinite(v) ? v : null;
  renderValue();
});

// ---------- buttons ----------
$("submit").onclick = () => submit(false);
$("cant").onclick = () => submit(true);
$("skip").onclick = skip;
$("demo").onclick = demonstrate;
$("play").onclick = () => viewer.toggle();
$("step-back").onclick = () => viewer.step(-1);
$("step-fwd").onclick = () => viewer.step(1);
$("scrub").oninput = () => viewer.seek(Number($("scrub").value));
$("help-button").onclick = () => $("help").classList.remove("hidden");
$("estop").onclick = emergencyStop;
$("help").onclick = (e) => { if (e.target === $("help")) $("help").classList.add("hidden"); };
$("sound").checked = localStorage.getItem("arl-sound") === "1";
$("sound").onchange = () => localStorage.setItem("arl-sound", $("sound").checked ? "1" : "0");
// Buttons must not keep the keyboard focus: Enter and space belong to the rating.
for (const b of document.querySelectorAll("button, select, input[type=checkbox], input[type=range]")) {
  b.addEventListener("focus", () => b.blur());
}

function beep() {
  try {
    const a = new AudioContext(), o = a.createOscillator(), g = a.createGain();
    o.frequency.value = 880; g.gain.value = 0.08;
    o.connect(g); g.connect(a.destination); o.start(); o.stop(a.currentTime + 0.15);
  } catch (err) { /* no audio: the title still counts */ }
}
function esc(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
}

showNothing();
connect();
