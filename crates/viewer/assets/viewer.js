// The skfacl episode and results viewer: playback of recorded episodes on a canvas
// (paths, headings, Apollonius circles, capture distance, goal, closest approach)
// with a side panel of the exact values at the shown instant. No network: the data
// is the JSON document in the page. `window.skfaclViewer` exposes the state.
(function () {
  "use strict";

  var PURSUER_COLOURS = ["#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#17becf", "#bcbd22"];
  var EVADER_COLOUR = "#d62728";
  var DASHES = [[], [8, 5], [2, 4], [12, 4, 2, 4]];
  var MAX_DRAWN_POINTS = 5000;

  function decode(b64) {
    if (b64 === null || b64 === undefined) { return null; }
    var bin = atob(b64);
    var n = bin.length;
    var bytes = new Uint8Array(n);
    for (var i = 0; i < n; i++) { bytes[i] = bin.charCodeAt(i); }
    var view = new DataView(bytes.buffer);
    var out = new Float64Array(n / 8);
    for (var k = 0; k < out.length; k++) { out[k] = view.getFloat64(8 * k, true); }
    return out;
  }

  function decodeEpisode(raw) {
    var e = {
      label: raw.label, instants: raw.instants, stride: raw.stride,
      index: decode(raw.index), time: decode(raw.time),
      evader: { x: decode(raw.evader.x), y: decode(raw.evader.y),
                heading: decode(raw.evader.heading), speed: raw.evader.speed },
      pursuers: raw.pursuers.map(function (p) {
        return { x: decode(p.x), y: decode(p.y), heading: decode(p.heading),
                 distance: decode(p.distance), guide: decode(p.guide),
                 correction: decode(p.correction), reward: decode(p.reward), speed: p.speed };
      }),
      capture: raw.capture_distance, goal: raw.goal, closest: raw.closest
    };
    e.kept = e.time.length;
    return e;
  }

  function el(tag, attrs, text) {
    var node = document.createElement(tag);
    if (attrs) { Object.keys(attrs).forEach(function (k) { node.setAttribute(k, attrs[k]); }); }
    if (text !== undefined) { node.textContent = text; }
    return node;
  }

  function fmt(v, digits) {
    if (v === null || v === undefined || Number.isNaN(v)) { return "—"; }
    return v.toFixed(digits === undefined ? 2 : digits);
  }

  function degrees(rad) { return rad * 180 / Math.PI; }

  // Largest kept index of `e` whose time is <= t.
  function indexAt(e, t) {
    var lo = 0, hi = e.kept - 1;
    if (t >= e.time[hi]) { return hi; }
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (e.time[mid] <= t) { lo = mid; } else { hi = mid - 1; }
    }
    return lo;
  }

  function Player(container, episodes) {
    this.episodes = episodes;
    var primary = 0;
    episodes.forEach(function (e, i) {
      if (e.time[e.kept - 1] > episodes[primary].time[episodes[primary].kept - 1]) { primary = i; }
    });
    this.primary = episodes[primary];
    this.position = 0;
    this.playing = false;
    this.speed = 1;
    this.last = null;
    this.bounds = this.computeBounds();
    this.build(container);
    this.seek(0);
  }

  Player.prototype.computeBounds = function () {
    var b = { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity };
    function add(x, y) {
      if (x < b.x0) { b.x0 = x; } if (x > b.x1) { b.x1 = x; }
      if (y < b.y0) { b.y0 = y; } if (y > b.y1) { b.y1 = y; }
    }
    this.episodes.forEach(function (e) {
      var agents = [e.evader].concat(e.pursuers);
      agents.forEach(function (a) { for (var k = 0; k < e.kept; k++) { add(a.x[k], a.y[k]); } });
      if (e.goal) { add(e.goal.x - e.goal.radius, e.goal.y - e.goal.radius); add(e.goal.x + e.goal.radius, e.goal.y + e.goal.radius); }
    });
    var span = Math.max(b.x1 - b.x0, b.y1 - b.y0, 1e-9);
    var pad = 0.06 * span;
    b.x0 -= pad; b.x1 += pad; b.y0 -= pad; b.y1 += pad;
    return b;
  };

  Player.prototype.build = function (container) {
    var self = this;
    var root = el("div", { "class": "player" });
    var stage = el("div", { "class": "stage" });
    this.canvas = el("canvas", { width: "720", height: "540", "class": "view" });
    stage.appendChild(this.canvas);
    var controls = el("div", { "class": "controls" });
    this.playButton = el("button", { type: "button", "class": "play" }, "Play");
    this.playButton.addEventListener("click", function () { self.toggle(); });
    this.slider = el("input", { type: "range", min: "0", max: String(this.primary.kept - 1), value: "0", step: "1", "class": "time" });
    this.slider.addEventListener("input", function () { self.pause(); self.seek(Number(self.slider.value)); });
    this.speedSelect = el("select", { "class": "speed", title: "playback speed" });
    [0.25, 0.5, 1, 2, 4, 8, 16].forEach(function (s) {
      var o = el("option", { value: String(s) }, s + "×");
      if (s === 1) { o.selected = true; }
      self.speedSelect.appendChild(o);
    });
    this.speedSelect.addEventListener("change", function () { self.speed = Number(self.speedSelect.value); });
    this.clock = el("span", { "class": "clock" });
    controls.appendChild(this.playButton);
    controls.appendChild(this.speedSelect);
    controls.appendChild(this.slider);
    controls.appendChild(this.clock);
    stage.appendChild(controls);
    var note = this.episodes.filter(function (e) { return e.stride > 1; }).map(function (e) {
      return e.label + ": " + e.instants + " step instants, every " + e.stride +
        "th embedded with its exact values (and the last and closest-approach instants)";
    });
    if (note.length) { stage.appendChild(el("p", { "class": "note" }, note.join("; "))); }
    stage.appendChild(this.legend());
    this.panel = el("div", { "class": "panel" });
    root.appendChild(stage);
    root.appendChild(this.panel);
    container.appendChild(root);
  };

  Player.prototype.legend = function () {
    var box = el("div", { "class": "legend" });
    var multi = this.episodes.length > 1;
    this.episodes.forEach(function (e, j) {
      var line = el("div");
      var dash = DASHES[j % DASHES.length].length ? " (dashed " + (j + 1) + ")" : " (solid)";
      line.appendChild(el("b", null, e.label + (multi ? dash : "") + ": "));
      line.appendChild(el("span", { style: "color:" + EVADER_COLOUR }, "evader "));
      e.pursuers.forEach(function (_, i) {
        line.appendChild(el("span", { style: "color:" + PURSUER_COLOURS[i % PURSUER_COLOURS.length] }, "P" + i + " "));
      });
      box.appendChild(line);
    });
    box.appendChild(el("div", { "class": "note" },
      "Arrows: flown heading (solid) and the guide's heading (hollow); circles: each pursuer's Apollonius circle (thin), capture distance (dotted); × marks the closest approach; green disc: goal."));
    return box;
  };

  Player.prototype.toggle = function () { if (this.playing) { this.pause(); } else { this.play(); } };

  Player.prototype.play = function () {
    var self = this;
    if (this.position >= this.primary.kept - 1) { this.seek(0); }
    this.playing = true;
    this.playButton.textContent = "Pause";
    this.last = null;
    this.carry = 0;
    function frame(now) {
      if (!self.playing) { return; }
      if (self.last !== null) {
        // One playback in about 10 s at 1×, whatever the episode's length.
        var rate = Math.max(self.primary.kept / 10, 1) * self.speed;
        self.carry += rate * (now - self.last) / 1000;
        var advance = Math.floor(self.carry);
        if (advance > 0) {
          self.carry -= advance;
          self.seek(Math.min(self.position + advance, self.primary.kept - 1));
        }
        if (self.position >= self.primary.kept - 1) { self.pause(); return; }
      }
      self.last = now;
      window.requestAnimationFrame(frame);
    }
    window.requestAnimationFrame(frame);
  };

  Player.prototype.pause = function () {
    this.playing = false;
    this.playButton.textContent = "Play";
  };

  Player.prototype.seek = function (position) {
    var p = Math.max(0, Math.min(Math.round(position), this.primary.kept - 1));
    this.position = p;
    this.slider.value = String(p);
    this.draw();
    this.updatePanel();
  };

  // The kept index each episode shows: the primary's position, the others at the
  // same time (their last instant once they ended).
  Player.prototype.shown = function () {
    var self = this;
    var t = this.primary.time[this.position];
    return this.episodes.map(function (e) { return e === self.primary ? self.position : indexAt(e, t); });
  };

  Player.prototype.state = function () {
    var shown = this.shown();
    return {
      position: this.position,
      playing: this.playing,
      episodes: this.episodes.map(function (e, j) {
        var k = shown[j];
        return {
          label: e.label,
          step: e.index[k],
          time: e.time[k],
          evader: { x: e.evader.x[k], y: e.evader.y[k], heading: e.evader.heading[k] },
          pursuers: e.pursuers.map(function (p) {
            return {
              x: p.x[k], y: p.y[k], heading: p.heading[k], distance: p.distance[k],
              guide: p.guide ? p.guide[k] : null,
              correction: p.correction ? p.correction[k] : null,
              reward: p.reward ? p.reward[k] : null
            };
          })
        };
      })
    };
  };

  Player.prototype.updatePanel = function () {
    var state = this.state();
    var self = this;
    this.clock.textContent = "t = " + fmt(state.episodes[0].time, 2) + " s";
    this.panel.textContent = "";
    state.episodes.forEach(function (s, j) {
      var e = self.episodes[j];
      var box = el("section", { "class": "values", "data-episode": String(j) });
      box.appendChild(el("h3", null, s.label));
      box.appendChild(el("div", { "data-field": "time" }, "t = " + fmt(s.time, 3) + " s (instant " + s.step + " of " + (e.instants - 1) + ")"));
      var table = el("table");
      var head = el("tr");
      ["", "x", "y", "heading °", "distance", "guide °", "correction °", "reward"].forEach(function (h) { head.appendChild(el("th", null, h)); });
      table.appendChild(head);
      function row(name, a, colour) {
        var tr = el("tr", { "data-agent": name });
        tr.appendChild(el("th", { style: "color:" + colour }, name));
        [[a.x, 3], [a.y, 3], [degrees(a.heading), 2], [a.distance, 3],
         [a.guide === null || a.guide === undefined ? null : degrees(a.guide), 2],
         [a.correction === null || a.correction === undefined ? null : degrees(a.correction), 2],
         [a.reward, 4]].forEach(function (c) { tr.appendChild(el("td", null, fmt(c[0], c[1]))); });
        table.appendChild(tr);
      }
      row("evader", s.evader, EVADER_COLOUR);
      s.pursuers.forEach(function (p, i) { row("P" + i, p, PURSUER_COLOURS[i % PURSUER_COLOURS.length]); });
      box.appendChild(table);
      (e.closest || []).forEach(function (c, i) {
        box.appendChild(el("div", { "class": "note" },
          "P" + i + " closest approach: " + fmt(c.distance, 3) + " at t = " + fmt(e.time[indexOfStep(e, c.instant)], 2) +
          " s (exact between samples: " + fmt(c.exact_distance, 3) + " at " + fmt(c.exact_time, 3) + " s)"));
      });
      if (e.capture !== null && e.capture !== undefined) {
        box.appendChild(el("div", { "class": "note" }, "capture distance " + fmt(e.capture, 2)));
      }
      self.panel.appendChild(box);
    });
  };

  // The kept index of original instant `step` (it is always kept).
  function indexOfStep(e, step) {
    var lo = 0, hi = e.kept - 1;
    while (lo < hi) {
      var mid = (lo + hi) >> 1;
      if (e.index[mid] < step) { lo = mid + 1; } else { hi = mid; }
    }
    return lo;
  }

  Player.prototype.draw = function () {
    var c = this.canvas, ctx = c.getContext("2d");
    var b = this.bounds;
    var scale = Math.min(c.width / (b.x1 - b.x0), c.height / (b.y1 - b.y0));
    var ox = (c.width - scale * (b.x1 - b.x0)) / 2, oy = (c.height - scale * (b.y1 - b.y0)) / 2;
    function sx(x) { return ox + (x - b.x0) * scale; }
    function sy(y) { return c.height - oy - (y - b.y0) * scale; }
    var arrow = 0.05 * Math.min(c.width, c.height);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, c.width, c.height);
    ctx.strokeStyle = "#e6e6e6";
    ctx.lineWidth = 1;
    ctx.strokeRect(0.5, 0.5, c.width - 1, c.height - 1);
    var shown = this.shown();
    this.episodes.forEach(function (e, j) {
      var k = shown[j];
      var dash = DASHES[j % DASHES.length];
      if (e.goal) {
        ctx.setLineDash([]);
        ctx.fillStyle = "rgba(44,160,44,0.18)";
        ctx.beginPath(); ctx.arc(sx(e.goal.x), sy(e.goal.y), e.goal.radius * scale, 0, 2 * Math.PI); ctx.fill();
      }
      var step = Math.max(1, Math.ceil(e.kept / MAX_DRAWN_POINTS));
      function path(a, colour) {
        ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.setLineDash(dash);
        ctx.beginPath(); ctx.moveTo(sx(a.x[0]), sy(a.y[0]));
        for (var q = step; q < k; q += step) { ctx.lineTo(sx(a.x[q]), sy(a.y[q])); }
        ctx.lineTo(sx(a.x[k]), sy(a.y[k]));
        ctx.stroke();
      }
      function heading(x, y, h, colour, hollow) {
        var x1 = sx(x) + arrow * Math.cos(h), y1 = sy(y) - arrow * Math.sin(h);
        ctx.setLineDash(hollow ? [4, 3] : []);
        ctx.strokeStyle = colour; ctx.lineWidth = hollow ? 1.5 : 2.5;
        ctx.beginPath(); ctx.moveTo(sx(x), sy(y)); ctx.lineTo(x1, y1); ctx.stroke();
        var wing = 0.3 * arrow;
        ctx.setLineDash([]);
        ctx.beginPath();
        ctx.moveTo(x1, y1);
        ctx.lineTo(x1 - wing * Math.cos(h - 0.4), y1 + wing * Math.sin(h - 0.4));
        ctx.lineTo(x1 - wing * Math.cos(h + 0.4), y1 + wing * Math.sin(h + 0.4));
        ctx.closePath();
        if (hollow) { ctx.stroke(); } else { ctx.fillStyle = colour; ctx.fill(); }
      }
      path(e.evader, EVADER_COLOUR);
      e.pursuers.forEach(function (p, i) { path(p, PURSUER_COLOURS[i % PURSUER_COLOURS.length]); });
      var ex = e.evader.x[k], ey = e.evader.y[k];
      e.pursuers.forEach(function (p, i) {
        var colour = PURSUER_COLOURS[i % PURSUER_COLOURS.length];
        var px = p.x[k], py = p.y[k];
        // The Apollonius circle (eq. 14): points the pursuer and the evader reach at
        // once; it surrounds the (slower) pursuer.
        if (p.speed && e.evader.speed && p.speed < e.evader.speed) {
          var l2 = Math.pow(p.speed / e.evader.speed, 2);
          var cx = (px - l2 * ex) / (1 - l2), cy = (py - l2 * ey) / (1 - l2);
          var r = Math.sqrt(l2) * Math.hypot(ex - px, ey - py) / (1 - l2);
          ctx.setLineDash([]); ctx.strokeStyle = colour; ctx.globalAlpha = 0.45; ctx.lineWidth = 1;
          ctx.beginPath(); ctx.arc(sx(cx), sy(cy), r * scale, 0, 2 * Math.PI); ctx.stroke();
          ctx.globalAlpha = 1;
        }
        if (e.capture) {
          ctx.setLineDash([2, 3]); ctx.strokeStyle = colour; ctx.lineWidth = 1;
          ctx.beginPath(); ctx.arc(sx(px), sy(py), Math.max(e.capture * scale, 2), 0, 2 * Math.PI); ctx.stroke();
        }
        var c0 = (e.closest || [])[i];
        if (c0 && c0.instant <= e.index[k]) {
          var q = indexOfStep(e, c0.instant);
          ctx.setLineDash([]); ctx.strokeStyle = colour; ctx.lineWidth = 1.5;
          var mx = sx(p.x[q]), my = sy(p.y[q]), nx = sx(e.evader.x[q]), ny = sy(e.evader.y[q]);
          ctx.beginPath(); ctx.moveTo(mx, my); ctx.lineTo(nx, ny); ctx.stroke();
          ctx.beginPath(); ctx.moveTo(mx - 5, my - 5); ctx.lineTo(mx + 5, my + 5); ctx.moveTo(mx - 5, my + 5); ctx.lineTo(mx + 5, my - 5); ctx.stroke();
        }
        if (p.guide && k > 0) { heading(px, py, p.guide[k], colour, true); }
        heading(px, py, p.heading[k], colour, false);
      });
      heading(ex, ey, e.evader.heading[k], EVADER_COLOUR, false);
    });
    ctx.setLineDash([]);
  };

  function curveCanvas(curve) {
    var c = el("canvas", { width: "720", height: "260", "class": "curve" });
    var ctx = c.getContext("2d");
    var x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    curve.series.forEach(function (s) {
      s.episode.forEach(function (v) { x0 = Math.min(x0, v); x1 = Math.max(x1, v); });
      s.value.forEach(function (v) { y0 = Math.min(y0, v); y1 = Math.max(y1, v); });
    });
    if (!(x1 > x0)) { x1 = x0 + 1; }
    if (!(y1 > y0)) { y1 = y0 + 1; }
    y0 = Math.min(0, y0);
    var L = 56, R = 10, T = 10, B = 30;
    function sx(x) { return L + (x - x0) / (x1 - x0) * (c.width - L - R); }
    function sy(y) { return c.height - B - (y - y0) / (y1 - y0) * (c.height - T - B); }
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, c.width, c.height);
    ctx.strokeStyle = "#999"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(L, T); ctx.lineTo(L, c.height - B); ctx.lineTo(c.width - R, c.height - B); ctx.stroke();
    ctx.fillStyle = "#333"; ctx.font = "12px sans-serif";
    ctx.fillText(fmt(y1, 1), 4, T + 10); ctx.fillText(fmt(y0, 1), 4, c.height - B);
    ctx.fillText("episode " + x0, L, c.height - 10);
    ctx.fillText(String(x1), c.width - R - 40, c.height - 10);
    curve.series.forEach(function (s, i) {
      var colour = PURSUER_COLOURS[i % PURSUER_COLOURS.length];
      ctx.strokeStyle = colour; ctx.lineWidth = 1.5;
      ctx.beginPath();
      s.episode.forEach(function (v, q) { if (q === 0) { ctx.moveTo(sx(v), sy(s.value[q])); } else { ctx.lineTo(sx(v), sy(s.value[q])); } });
      ctx.stroke();
      ctx.fillStyle = colour;
      ctx.fillText(s.name, c.width - R - 90 + 40 * i, T + 12);
    });
    ctx.fillStyle = "#333";
    ctx.fillText(curve.measure, L + 6, T + 12);
    return c;
  }

  function section(parent, title) {
    var s = el("section", { "class": "block" });
    s.appendChild(el("h2", null, title));
    parent.appendChild(s);
    return s;
  }

  function showResults(root, results, api) {
    var head = section(root, "Results: " + results.name);
    var nav = el("ul", { "class": "index" });
    head.appendChild(nav);
    function link(title, id) {
      var li = el("li"); var a = el("a", { href: "#" + id }, title); li.appendChild(a); nav.appendChild(li);
    }
    var prefix = "r" + api.folders + "-";
    api.folders += 1;
    if (results.episodes.length) {
      link("Runs (" + results.episodes.length + " trajectories)", prefix + "runs");
      var runs = section(root, "Runs");
      runs.id = prefix + "runs";
      results.episodes.forEach(function (raw) {
        var item = el("div", { "class": "run", "data-run": raw.label });
        var button = el("button", { type: "button", "class": "open" }, "play");
        item.appendChild(button);
        item.appendChild(el("span", { "class": "run-name" }, " " + raw.label + " (" + raw.instants + " instants)"));
        var slot = el("div");
        item.appendChild(slot);
        var player = null;
        button.addEventListener("click", function () {
          if (player === null) {
            player = new Player(slot, [decodeEpisode(raw)]);
            api.players.push(player);
            button.textContent = "hide";
          } else {
            slot.hidden = !slot.hidden;
            button.textContent = slot.hidden ? "show" : "hide";
          }
        });
        runs.appendChild(item);
      });
    }
    if (results.curves.length) {
      link("Learning curves (" + results.curves.length + " runs)", prefix + "curves");
      var curves = section(root, "Learning curves");
      curves.id = prefix + "curves";
      curves.appendChild(el("p", { "class": "note" }, "Per run: the measure at each evaluation (the greedy miss per pursuer, or the two-sided game's payoff) against the training episode."));
      var select = el("select", { "class": "curve-choice" });
      results.curves.forEach(function (c, i) { select.appendChild(el("option", { value: String(i) }, c.id)); });
      var holder = el("div");
      function showCurve() { holder.textContent = ""; holder.appendChild(curveCanvas(results.curves[Number(select.value)])); }
      select.addEventListener("change", showCurve);
      curves.appendChild(select);
      curves.appendChild(holder);
      showCurve();
    }
    results.documents.forEach(function (d, i) {
      link(d.name, prefix + "doc" + i);
      var s = section(root, d.name);
      s.id = prefix + "doc" + i;
      var body = el("div", { "class": "doc" });
      body.innerHTML = d.html;
      s.appendChild(body);
    });
    if (results.figures.length) {
      link("Figures (" + results.figures.length + ")", prefix + "figures");
      var figs = section(root, "Figures");
      figs.id = prefix + "figures";
      results.figures.forEach(function (f) {
        var fig = el("figure");
        fig.appendChild(el("img", { src: f.uri, alt: f.name }));
        fig.appendChild(el("figcaption", null, f.name));
        figs.appendChild(fig);
      });
    }
  }

  function start() {
    var data = JSON.parse(document.getElementById("skfacl-data").textContent);
    var root = document.getElementById("skfacl-viewer");
    root.appendChild(el("h1", null, data.title));
    var api = {
      players: [],
      folders: 0,
      state: function (i) { return this.players[i || 0].state(); },
      seek: function (position, i) { this.players[i || 0].seek(position); return this.players[i || 0].state(); },
      play: function (i) { this.players[i || 0].play(); },
      pause: function (i) { this.players[i || 0].pause(); },
      ready: false
    };
    window.skfaclViewer = api;
    if (data.episodes.length) {
      api.players.push(new Player(root, data.episodes.map(decodeEpisode)));
    }
    data.results.forEach(function (r) { showResults(root, r, api); });
    api.ready = true;
  }

  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
})();
