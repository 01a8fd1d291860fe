// The overlay of a replay page of several parts (io::writeReplay of a ReplayPart list;
// inlined into io/detail/replay_page.hpp by tests/io/replay_assets.cpp, after page.js and only
// on such a page, so a one-part page has no byte of it). The data it reads, besides page.js's:
// - "parts": per part "label", "outline" ([x, y] vertices, body frame, m, as "object"'s),
//   "thickness" (m), "goal" ([x, y, yaw] or null), "planned" (x0, y0, x1, ... in pose units:
//   the planned path as a polyline; none: no plan) and, for every part after part 0 (whose
//   poses are the page's "pose"), "pose" encoded as the page's.
// page.js draws part 0 as its object (and its start). After every frame page.js draws (each
// writes #replay-query), this script draws on the top view, in each part's colour: the goal
// outlines (faint), the planned paths (dashed), the paths so far of parts 1.. (with the path
// box), their outlines at the frame's pose and every part's label. In test mode (#test) only
// the outlines of parts 1.., opaque #ff00ff as page.js draws part 0. Exports
// window.replayParts: count, labels, colour(j), pose(j, k) ([x, y, yaw], m and rad), drawn
// (the tick last drawn).
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('replay-data').textContent);
  var PARTS = D.parts || [], F = D.frames, U = D.units, R = window.replay;
  if (!R) throw new Error('the parts overlay needs the replay page (window.replay)');
  var TEST_COLOUR = '#ff00ff';
  // Part 0 in page.js's object green, so each part keeps one colour; none in page.js's start
  // blue or goal red.
  var COLOURS = ['#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
  function colour(j) { return COLOURS[j % COLOURS.length]; }
  function faint(hex, a) {
    var v = parseInt(hex.slice(1), 16);
    return 'rgba(' + (v >> 16) + ',' + ((v >> 8) & 255) + ',' + (v & 255) + ',' + a + ')';
  }
  // Planar poses per part and sample: x, y (m), yaw (rad).
  var POSES = PARTS.map(function (p, j) {
    var src = j === 0 ? D.pose : p.pose, out = new Float64Array(3 * F);
    for (var k = 0; k < F; ++k) {
      var w = src[7 * k + 3] * U.quaternion, x = src[7 * k + 4] * U.quaternion;
      var y = src[7 * k + 5] * U.quaternion, z = src[7 * k + 6] * U.quaternion;
      out[3 * k] = src[7 * k] * U.pose;
      out[3 * k + 1] = src[7 * k + 1] * U.pose;
      out[3 * k + 2] = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    }
    return out;
  });
  var PLANNED = PARTS.map(function (p) {
    var pts = [];
    for (var i = 0; i + 1 < p.planned.length; i += 2) pts.push([p.planned[i] * U.pose, p.planned[i + 1] * U.pose]);
    return pts;
  });
  function pose(j, k) { return [POSES[j][3 * k], POSES[j][3 * k + 1], POSES[j][3 * k + 2]]; }
  function placed(j, p) {  // part j's outline at planar pose p, world m
    var c = Math.cos(p[2]), s = Math.sin(p[2]);
    return PARTS[j].outline.map(function (v) { return [p[0] + c * v[0] - s * v[1], p[1] + s * v[0] + c * v[1]]; });
  }
  function heading(j) {  // body x to the outline's farthest crossing of that axis (page.js's)
    var o = PARTS[j].outline;
    return o.reduce(function (r, a, i) {
      var b = o[(i + 1) % o.length];
      if ((a[1] <= 0) === (b[1] <= 0)) return r;
      return Math.max(r, a[0] + (b[0] - a[0]) * (0 - a[1]) / (b[1] - a[1]));
    }, 0);
  }
  var HEADS = PARTS.map(function (p, j) { return heading(j); });

  var top = document.getElementById('top'), g = top.getContext('2d');
  var drawn = null;
  function draw() {
    var st = R.state(), k = st.tick;
    // World to canvas (CSS px): the page's own similarity, read through its API.
    var o = R.worldToPixel(0, 0), r = R.canvasRect(), s = R.scale();
    var ox = o.x - r.left - 1, oy = o.y - r.top - 1;
    function px(p) { return [ox + s * p[0], oy - s * p[1]]; }
    function line(pts, close) {
      g.beginPath();
      pts.forEach(function (p, i) { var q = px(p); if (i) g.lineTo(q[0], q[1]); else g.moveTo(q[0], q[1]); });
      if (close) g.closePath();
    }
    var dpr = Math.max(1, window.devicePixelRatio || 1);
    g.save();
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.setLineDash([]);
    if (st.test) {
      g.fillStyle = TEST_COLOUR;
      for (var t = 1; t < PARTS.length; ++t) { line(placed(t, pose(t, k)), true); g.fill(); }
    } else {
      PARTS.forEach(function (p, j) {  // goals, faint
        if (!p.goal) return;
        line(placed(j, p.goal), true);
        g.fillStyle = faint(colour(j), 0.08); g.fill();
        g.lineWidth = 1.2; g.setLineDash([2, 3]); g.strokeStyle = faint(colour(j), 0.6); g.stroke();
      });
      g.setLineDash([7, 5]); g.lineWidth = 1.6;
      PLANNED.forEach(function (pts, j) {  // planned paths, dashed
        if (pts.length < 2) return;
        g.strokeStyle = faint(colour(j), 0.85); line(pts, false); g.stroke();
      });
      g.setLineDash([]);
      for (var j = 1; j < PARTS.length; ++j) {
        var c = colour(j);
        if (st.showPath) {  // the path so far, as page.js draws part 0's
          var so = [];
          for (var i = 0; i <= k; ++i) so.push([POSES[j][3 * i], POSES[j][3 * i + 1]]);
          g.strokeStyle = faint(c, 0.9); g.lineWidth = 1.4; line(so, false); g.stroke();
        }
        var p = pose(j, k);
        line(placed(j, p), true);
        g.fillStyle = faint(c, 0.22); g.fill(); g.lineWidth = 2; g.strokeStyle = c; g.stroke();
        var a = px(p), b = px([p[0] + HEADS[j] * Math.cos(p[2]), p[1] + HEADS[j] * Math.sin(p[2])]);
        g.lineWidth = 2.2; g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); g.stroke();
      }
      g.font = '600 12px system-ui, sans-serif'; g.textAlign = 'center'; g.textBaseline = 'middle';
      g.lineJoin = 'round';
      PARTS.forEach(function (p, j) {  // labels, over the part, haloed to read on anything
        var q = px(pose(j, k));
        g.lineWidth = 3; g.strokeStyle = 'rgba(255,255,255,0.9)'; g.strokeText(p.label, q[0], q[1] - 12);
        g.fillStyle = colour(j); g.fillText(p.label, q[0], q[1] - 12);
      });
    }
    g.restore();
    drawn = k;
    var info = document.getElementById('partsInfo');
    if (info) {
      info.textContent = PARTS.map(function (p, j) {
        var q = pose(j, k), e = p.goal ? ' \u00b7 ' + (Math.hypot(q[0] - p.goal[0], q[1] - p.goal[1]) * 1000).toFixed(1) + ' mm to goal' : '';
        return p.label + ' (' + (q[0] * 1000).toFixed(1) + ', ' + (q[1] * 1000).toFixed(1) + ') mm' + e;
      }).join('\n');
    }
  }

  // The panel: one line per part; the legend: a swatch per part.
  var infoBox = document.getElementById('info');
  if (infoBox) {
    var d = document.createElement('div'); d.id = 'partsInfo'; d.style.whiteSpace = 'pre';
    infoBox.appendChild(d);
  }
  var legend = document.getElementById('legend');
  if (legend) {
    Array.prototype.forEach.call(legend.children, function (e) {
      if (e.textContent === 'start') e.textContent = 'start of part 0';
      if (e.textContent === 'object, heading line, path so far') e.textContent = 'part 0, heading line, path so far';
    });
    PARTS.forEach(function (p, j) {
      var a = document.createElement('div'); a.className = 'sw';
      a.style.cssText = 'background: ' + faint(colour(j), 0.22) + '; border: 2px solid ' + colour(j);
      var b = document.createElement('div'); b.textContent = p.label + ' (goal faint, plan dashed)';
      legend.appendChild(a); legend.appendChild(b);
    });
  }
  // page.js writes #replay-query after every frame it draws: draw over that frame (a
  // microtask, so before the frame is painted).
  new MutationObserver(draw).observe(document.getElementById('replay-query'), { childList: true, characterData: true, subtree: true });
  window.replayParts = {
    count: PARTS.length, labels: PARTS.map(function (p) { return p.label; }), colour: colour,
    pose: pose, drawn: function () { return drawn; }
  };
  draw();  // page.js drew its first frame before this script ran
})();
