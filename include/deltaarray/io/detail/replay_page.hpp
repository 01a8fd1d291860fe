#pragma once
/// @file
/// The replay page (io/replay.hpp), inlined from assets/replay/page.html, page.css and
/// page.js by tests/io/replay_assets.cpp: edit those files, then run
/// `replay_assets --write .` (ctest io.replay_assets fails while this header and the
/// assets differ). Not API.
///
/// The page is kReplayPageBeforeTitle, the title (HTML-escaped), kReplayPageBeforeData,
/// the JSON of replayData(), kReplayPageAfterData, on a page of several parts
/// kReplayPageParts (the overlay script, assets/replay/parts.js), and kReplayPageEnd;
/// each an array of pieces to append in order. The data's encoding is documented in
/// assets/replay/page.js and parts.js.

namespace deltaarray::detail {

/// From the page's start to its title.
inline constexpr const char* kReplayPageBeforeTitle[] = {
    R"deltaarray_page(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="deltaarray io::writeReplay">
<title>)deltaarray_page",
};

/// From the title's end to the data: the style, the page's body.
inline constexpr const char* kReplayPageBeforeData[] = {
    R"deltaarray_page(</title>
<style>
  :root { --ink: #1f2933; --muted: #616e7c; --line: #cbd2d9; --panel: #f5f7fa; }
  * { box-sizing: border-box; }
  body { margin: 0; padding: 12px 16px; font: 13px/1.4 system-ui, -apple-system, "Segoe UI",
         Roboto, "DejaVu Sans", sans-serif; color: var(--ink); background: #fff; }
  h1 { font-size: 16px; margin: 0 0 8px; font-weight: 600; }
  #layout { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
  canvas { display: block; box-sizing: content-box; background: #fff; border: 1px solid var(--line); }
  #panel { width: 400px; display: flex; flex-direction: column; gap: 10px; }
  #info { background: var(--panel); border: 1px solid var(--line); padding: 8px 10px;
          font-variant-numeric: tabular-nums; }
  #info div { white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
  #time { font-size: 15px; font-weight: 600; }
  .ok { color: #1e7b34; font-weight: 600; } .bad { color: #b3261e; font-weight: 600; }
  #controls { display: flex; flex-wrap: wrap; align-items: center; gap: 8px; margin: 10px 0 4px; }
  #controls button { font: inherit; min-width: 36px; padding: 3px 8px; cursor: pointer;
                     border: 1px solid #9aa5b1; border-radius: 4px; background: #fff; }
  #controls button:hover { background: #eef2f7; }
  #scrub { flex: 1 1 260px; }
  #help { color: var(--muted); }
  #legend { display: grid; grid-template-columns: auto 1fr; gap: 3px 8px; align-items: center;
            color: var(--muted); }
  .sw { width: 22px; height: 12px; border: 1px solid #9aa5b1; }
  #ramp { width: 100%; height: 10px; border: 1px solid #9aa5b1;
          background: linear-gradient(90deg, #440154, #3b528b, #21918c, #5ec962, #fde725); }
  #replay-query { display: none; }
</style>
</head>
<body>
<script>
  // First, before anything can fail: every error of the page is kept (window.replayErrors)
  // and shown, so a broken page never looks like a still one.
  window.replayErrors = [];
  window.addEventListener('error', function (e) {
    window.replayErrors.push(String(e.message || e.error || e));
    var q = document.getElementById('replay-query');
    if (q) q.textContent = JSON.stringify({ ready: false, errors: window.replayErrors });
  });
  window.addEventListener('unhandledrejection', function (e) {
    window.replayErrors.push('unhandled rejection: ' + e.reason);
  });
</script>
<h1 id="title"></h1>
<div id="layout">
  <div>
    <canvas id="top" width="600" height="500" aria-label="top view of the array"></canvas>
    <div id="controls">
      <button id="back" title="a tick back (left arrow)">&#9664;&#9664;</button>
      <button id="play" title="play / pause (space)">&#9654;</button>
      <button id="fwd" title="a tick forward (right arrow)">&#9654;&#9654;</button>
      <input id="scrub" type="range" min="0" max="0" value="0" step="1" aria-label="tick">
      <label>speed <select id="speed">
        <option value="0.25">0.25x</option><option value="0.5">0.5x</option>
        <option value="1" selected>1x</option><option value="2">2x</option>
        <option value="4">4x</option></select></label>
      <label><input id="showField" type="checkbox" checked> field</label>
      <label><input id="showPath" type="checkbox" checked> path</label>
    </div>
    <div id="help">space play/pause &middot; &larr;/&rarr; a tick &middot; Home/End &middot;
      f field &middot; &minus;/+ speed &middot; link a tick: #tick=K</div>
  </div>
  <div id="panel">
    <div id="info">
      <div id="time"></div><div id="status"></div><div id="error"></div>
      <div id="pose"></div><div id="contacts"></div><div id="perf"></div>
    </div>
    <canvas id="side" width="400" height="230" aria-label="side view"></canvas>
    <div id="sideCaption" style="color: var(--muted)"></div>
    <div id="legend"></div>
  </div>
</div>
<pre id="replay-query">{"ready": false}</pre>
<script type="application/json" id="replay-data">)deltaarray_page",
};

/// From the data's end to the script's end.
inline constexpr const char* kReplayPageAfterData[] = {
    R"deltaarray_page(</script>
<script>
// The replay page's script (io/replay.hpp; inlined into io/detail/replay_page.hpp by
// tests/io/replay_assets.cpp). The encoding of the data it decodes (all integers in the
// "units" of the data, m, s and m/s):
// - "centres": x0, y0, x1, y1, ...; "cells": per delta, vertex offsets from its centre;
// - "t": sample times as differences from the previous one (the first from 0);
// - "pose": per sample x, y, z, qw, qx, qy, qz (world_R_object);
// - "tips": per sample and fingertip x - cx, y - cy, z, each the difference from the same
//   value in the previous sample (the first sample's from 0);
// - "contacts": per sample a hexadecimal string, bit b of character j for fingertip 4j + b;
// - "asleep": none, or per sample the deltas parked by footprint activation, as "contacts";
// - "field": none, one or one frame per sample of vx0, vy0, vx1, ..., each frame the
//   difference from the previous one (the first from 0);
// - "walls", "parked": delta indices;
// - "faults": per fault kind (sim/faults.hpp kFaultKinds) its name, colour, mark ("cross",
//   "square" or "dashed_ring"), meaning and its "deltas" (indices). Version 2: version 1 had
//   "faults" as {dead, stuck, weak} index lists.
// - "object": "shape" ("cuboid", "disk" or "polygon"), "sizeX", "sizeY" (a polygon's: twice
//   its bounding radius), "thickness" (m) and "outline": the footprint's vertices as [x, y]
//   (body frame, m, not quantised, counter-clockwise; a disk as a 48-gon), from which every
//   shape is drawn. "polygon" and "outline" were added within version 2: each page carries
//   its own data, so no older page reads them.
// No library, no network: canvas 2D, requestAnimationFrame while playing.
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('replay-data').textContent);
  if (D.format !== 'deltaarray-replay' || D.version !== 2) throw new Error('not a replay: ' + D.format);
  var N = D.deltas, F = D.frames, U = D.units;
  var TEST_COLOUR = '#ff00ff';  // only the object in test mode is drawn in this colour

  // ---- decoding ---------------------------------------------------------------------------
  var T = new Float64Array(F), P = new Float64Array(7 * F);
  (function () {
    var acc = 0;
    for (var k = 0; k < F; ++k) { acc += D.t[k]; T[k] = acc * U.time; }
    for (var j = 0; j < 7 * F; ++j) P[j] = D.pose[j] * (j % 7 < 3 ? U.pose : U.quaternion);
  })();
  var CX = new Float64Array(N), CY = new Float64Array(N);
  for (var i = 0; i < N; ++i) { CX[i] = D.centres[2 * i] * U.length; CY[i] = D.centres[2 * i + 1] * U.length; }
  var TIPS = new Float64Array(3 * N * F), CONTACT = new Uint8Array(N * F), CONTACTS = new Int32Array(F);
  var ASLEEP = new Uint8Array(N * F), ASLEEPS = new Int32Array(F);
  function bits(hex, k, out, counts) {  // one bit per delta (replayBits)
    for (var d = 0; d < N; ++d) {
      var on = (parseInt(hex.charAt(d >> 2), 16) >> (d & 3)) & 1;
      out[k * N + d] = on; counts[k] += on;
    }
  }
  (function () {
    var acc = new Float64Array(3 * N), m = 3 * N;
    for (var k = 0; k < F; ++k) {
      for (var j = 0; j < m; ++j) {
        acc[j] += D.tips[k * m + j];
        var c = j % 3, d = (j - c) / 3;
        TIPS[k * m + j] = acc[j] * U.length + (c === 0 ? CX[d] : c === 1 ? CY[d] : 0);
      }
      bits(D.contacts[k], k, CONTACT, CONTACTS);
      if (D.asleep.length) bits(D.asleep[k], k, ASLEEP, ASLEEPS);
    }
  })();
  var FIELD = (function () {  // frames as differences from the previous one
    var acc = new Float64Array(2 * N);
    return D.field.map(function (f) { return f.map(function (v, j) { acc[j] += v; return acc[j] * U.speed; }); });
  })();
  var maxSpeed = 0;
  FIELD.forEach(function (f) { for (var j = 0; j < N; ++j) maxSpeed = Math.max(maxSpeed, Math.hypot(f[2 * j], f[2 * j + 1])); });
  var WALL = new Uint8Array(N), PARKED = new Uint8Array(N), FAULT = new Array(N).fill(null);
  D.walls.forEach(function (j) { WALL[j] = 1; });
  D.parked.forEach(function (j) { PARKED[j] = 1; });
  D.faults.forEach(function (kind) { kind.deltas.forEach(function (j) { FAULT[j] = kind; }); });
  var zMin = Infinity, zMax = -Infinity;
  for (var k0 = 0; k0 < F * N; ++k0) { zMin = Math.min(zMin, TIPS[3 * k0 + 2]); zMax = Math.max(zMax, TIPS[3 * k0 + 2]); }
  if (!(zMax > zMin)) { zMax = zMin + 1e-3; }

  // ---- geometry ---------------------------------------------------------------------------
  function quat(k) { return [P[7 * k + 3], P[7 * k + 4], P[7 * k + 5], P[7 * k + 6]]; }
  function rotate(q, v) {  // q v q*, q = (w, x, y, z)
    var w = q[0], x = q[1], y = q[2], z = q[3];
    var tx = 2 * (y * v[2] - z * v[1]), ty = 2 * (z * v[0] - x * v[2]), tz = 2 * (x * v[1] - y * v[0]);
    return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
  }
  function yawOf(q) { return Math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3])); }
  function tiltOf(q) { var z = rotate(q, [0, 0, 1]); return Math.acos(Math.max(-1, Math.min(1, z[2]))); }
  var O = D.object, HZ = O.thickness / 2;
  // Every shape is drawn from its outline's vertices (body frame, m): a cuboid's corners, a
  // disk's 48-gon, a polygon's vertices.
  var RADIUS = O.outline.reduce(function (r, v) { return Math.max(r, Math.hypot(v[0], v[1])); }, 0);
  function outline(z) {  // body-frame footprint outline at height z
    return O.outline.map(function (v) { return [v[0], v[1], z]; });
  }
  // The heading mark's length: from the centre along body x to the outline's farthest
  // crossing of that axis (a cuboid's or disk's half-size x; a star's tip, not its bounding circle).
  var HEAD = O.outline.reduce(function (r, a, j) {
    var b = O.outline[(j + 1) % O.outline.length];
    if ((a[1] <= 0) === (b[1] <= 0)) return r;  // this edge does not cross the x axis
    return Math.max(r, a[0] + (b[0] - a[0]) * (0 - a[1]) / (b[1] - a[1]));
  }, 0);
  var BOTTOM = outline(-HZ), TOP = outline(HZ);
  function bodyToWorld(k, v) { var r = rotate(quat(k), v); return [r[0] + P[7 * k], r[1] + P[7 * k + 1], r[2] + P[7 * k + 2]]; }
  function poseOutline(p) {  // a planar pose [x, y, yaw]
    var c = Math.cos(p[2]), s = Math.sin(p[2]);
    return BOTTOM.map(function (v) { return [p[0] + c * v[0] - s * v[1], p[1] + s * v[0] + c * v[1]]; });
  }
  // The world region: every cell (or centre) with a margin.
  var minX = Infinity, maxX = -Infinity, minY = Infinity, maxY = -Infinity;
  function grow(x, y) { minX = Math.min(minX, x); maxX = Math.max(maxX, x); minY = Math.min(minY, y); maxY = Math.max(maxY, y); }
  for (var c0 = 0; c0 < N; ++c0) {
    grow(CX[c0], CY[c0]);
    var cell = D.cells[c0] || [];
    for (var v0 = 0; v0 < cell.length; v0 += 2) grow(CX[c0] + cell[v0] * U.length, CY[c0] + cell[v0 + 1] * U.length);
  }
  var margin = 0.25 * D.spacing;
  minX -= margin; maxX += margin; minY -= margin; maxY += margin;
  // Travel direction for the side view: start to goal, else first to last sample.
  var travel = (function () {
    var a = D.start, b = D.goal;
    var dx = b ? b[0] - a[0] : P[7 * (F - 1)] - P[0], dy = b ? b[1] - a[1] : P[7 * (F - 1) + 1] - P[1];
    var l = Math.hypot(dx, dy);
    return l > 1e-6 ? [dx / l, dy / l] : [1, 0];
  })();

  // ---- view state -------------------------------------------------------------------------
  var top = document.getElementById('top'), side = document.getElementById('side');
  var g = top.getContext('2d'), h = side.getContext('2d');
  // simTime: the playing clock (s of the record); played: real seconds played since play().
  var S = { tick: 0, playing: false, speed: 1, simTime: 0, played: 0, showField: FIELD.length > 0,
            showPath: true, test: false };
  var view = { scale: 1, pad: 14, width: 600, height: 500 };
  var drawn = null, drawTimes = [], drawCount = 0, lastFrameStamp = null;
  var dpr = Math.max(1, window.devicePixelRatio || 1);
  function layout() {
    // As large as the window allows beside the panel and above the controls.
    var w = Math.max(320, Math.min(860, window.innerWidth - 470));
    var hh = Math.max(300, window.innerHeight - 130);
    view.scale = Math.min((w - 2 * view.pad) / (maxX - minX), (hh - 2 * view.pad) / (maxY - minY));
    view.width = Math.round((maxX - minX) * view.scale + 2 * view.pad);
    view.height = Math.round((maxY - minY) * view.scale + 2 * view.pad);
    [[top, view.width, view.height], [side, 400, 230]].forEach(function (e) {
      e[0].style.width = e[1] + 'px'; e[0].style.height = e[2] + 'px';
      e[0].width = Math.round(e[1] * dpr); e[0].height = Math.round(e[2] * dpr);
    });
  }
  function cx(x) { return view.pad + (x - minX) * view.scale; }
  function cy(y) { return view.pad + (maxY - y) * view.scale; }

  // ---- colours ----------------------------------------------------------------------------
  var RAMP = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function heightColour(z) {
    var u = Math.max(0, Math.min(1, (z - zMin) / (zMax - zMin))) * (RAMP.length - 1);
    var i = Math.min(RAMP.length - 2, Math.floor(u)), f = u - i, a = RAMP[i], b = RAMP[i + 1];
    return 'rgb(' + Math.round(a[0] + f * (b[0] - a[0])) + ',' + Math.round(a[1] + f * (b[1] - a[1])) + ',' + Math.round(a[2] + f * (b[2] - a[2])) + ')';
  }
  var GROUP_FILL = ['#eef2f7', '#dde5ee', '#f3eee3', '#e4efe4', '#efe6f0', '#e6eef0'];
  var ASLEEP_FILL = '#ffffff';  // parked by footprint activation: white, fingertip faded
  var CONTACT_RING = '#e4572e', OBJECT = '#2ca02c', START = '#1f77b4', GOAL = '#d62728';

  // ---- drawing ----------------------------------------------------------------------------
  function path(ctx, pts, close) {
    ctx.beginPath();
    pts.forEach(function (p, j) { if (j) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
    if (close) ctx.closePath();
  }
  function px(p) { return [cx(p[0]), cy(p[1])]; }
  function arrow(ctx, x0, y0, x1, y1) {
    var a = Math.atan2(y1 - y0, x1 - x0), l = Math.min(6, 0.45 * Math.hypot(x1 - x0, y1 - y0));
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1);
    ctx.lineTo(x1 - l * Math.cos(a - 0.45), y1 - l * Math.sin(a - 0.45));
    ctx.moveTo(x1, y1); ctx.lineTo(x1 - l * Math.cos(a + 0.45), y1 - l * Math.sin(a + 0.45));
    ctx.stroke();
  }
  function drawTop(k) {
    var ctx = g, s = view.scale;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, view.width, view.height);
    // In test mode only the object is drawn, opaque in TEST_COLOUR on white: a screenshot
    // then tells exactly which part of each pixel it covers.
    if (!S.test) drawArray(ctx, k, s);
    drawObject(ctx, k);
  }
  function drawArray(ctx, k, s) {
    ctx.lineWidth = 0.8;
    for (var i = 0; i < N; ++i) {  // cells: phase group, walls dark, parked grey, asleep pale
      var cell = D.cells[i];
      if (!cell) continue;
      var pts = [];
      for (var v = 0; v < cell.length; v += 2) pts.push([cx(CX[i] + cell[v] * U.length), cy(CY[i] + cell[v + 1] * U.length)]);
      path(ctx, pts, true);
      ctx.fillStyle = WALL[i] ? '#52606d' : PARKED[i] ? '#c3cad3' : ASLEEP[k * N + i] ? ASLEEP_FILL : GROUP_FILL[(D.groups[i] || 0) % GROUP_FILL.length];
      ctx.fill(); ctx.strokeStyle = '#9aa5b1'; ctx.stroke();
    }
    if (S.showField && FIELD.length && maxSpeed > 0) {  // the field, longest arrow 0.45 spacing
      var f = FIELD[FIELD.length === F ? k : 0];
      ctx.strokeStyle = '#7b8794'; ctx.lineWidth = 1.2;
      for (var j = 0; j < N; ++j) {
        if (WALL[j] || PARKED[j] || ASLEEP[k * N + j]) continue;
        var vx = f[2 * j], vy = f[2 * j + 1], sp = Math.hypot(vx, vy);
        if (!(sp > 1e-9)) continue;
        var len = 0.45 * D.spacing * sp / maxSpeed;
        arrow(ctx, cx(CX[j]), cy(CY[j]), cx(CX[j] + len * vx / sp), cy(CY[j] + len * vy / sp));
      }
    }
    ctx.lineWidth = 1.6;  // start (dashed) and goal (dotted, with a cross)
    ctx.setLineDash([6, 4]); ctx.strokeStyle = START;
    path(ctx, poseOutline(D.start).map(px), true); ctx.stroke();
    if (D.goal) {
      ctx.setLineDash([2, 3]); ctx.strokeStyle = GOAL;
      if (D.goalHeading) { path(ctx, poseOutline(D.goal).map(px), true); ctx.stroke(); }
      ctx.setLineDash([]); ctx.lineWidth = 2.2;
      var gx = cx(D.goal[0]), gy = cy(D.goal[1]);
      ctx.beginPath(); ctx.moveTo(gx - 6, gy - 6); ctx.lineTo(gx + 6, gy + 6); ctx.moveTo(gx - 6, gy + 6); ctx.lineTo(gx + 6, gy - 6); ctx.stroke();
    }
    ctx.setLineDash([]);
    if (S.showPath) {  // the path so far
      ctx.strokeStyle = '#1f2933'; ctx.lineWidth = 1.4;
      ctx.beginPath();
      for (var q = 0; q <= k; ++q) { var X = cx(P[7 * q]), Y = cy(P[7 * q + 1]); if (q) ctx.lineTo(X, Y); else ctx.moveTo(X, Y); }
      ctx.stroke();
    }
    var r = Math.max(2, D.tipRadius * s), m = 3 * N * k;  // fingertips by height; contacts ringed
    for (var t = 0; t < N; ++t) {
      var tx = cx(TIPS[m + 3 * t]), ty = cy(TIPS[m + 3 * t + 1]);
      ctx.beginPath(); ctx.arc(tx, ty, r, 0, 2 * Math.PI);
      ctx.globalAlpha = ASLEEP[k * N + t] ? 0.35 : 1;
      ctx.fillStyle = heightColour(TIPS[m + 3 * t + 2]); ctx.fill();
      ctx.globalAlpha = 1;
      if (CONTACT[k * N + t]) { ctx.lineWidth = 2.5; ctx.strokeStyle = CONTACT_RING; ctx.stroke(); }
      else { ctx.lineWidth = 0.6; ctx.strokeStyle = 'rgba(31,41,51,0.55)'; ctx.stroke(); }
    }
    for (var u = 0; u < N; ++u) {  // faults: each kind's mark in its colour (the data's)
      if (!FAULT[u]) continue;
      var fx = cx(CX[u]), fy = cy(CY[u]), a = 0.28 * D.spacing * s;
      ctx.lineWidth = 2; ctx.strokeStyle = FAULT[u].colour;
      ctx.beginPath();
      drawMark(ctx, FAULT[u].mark, fx, fy, a);
      ctx.stroke(); ctx.setLineDash([]);
    }
  }
  // The path of a fault mark of half-size a at (x, y): the marks sim/faults.hpp may name.
  var MARK_WORDS = { cross: 'x', square: 'square', dashed_ring: 'dashed ring' };
  function drawMark(ctx, mark, x, y, a) {
    if (mark === 'cross') { ctx.moveTo(x - a, y - a); ctx.lineTo(x + a, y + a); ctx.moveTo(x - a, y + a); ctx.lineTo(x + a, y - a); }
    else if (mark === 'square') ctx.rect(x - a, y - a, 2 * a, 2 * a);
    else if (mark === 'dashed_ring') { ctx.setLineDash([3, 2]); ctx.arc(x, y, a, 0, 2 * Math.PI); }
    else throw new Error('unknown fault mark: ' + mark);
  }
  function drawObject(ctx, k) {  // its footprint (the bottom face, tilt included), heading
    var foot = BOTTOM.map(function (b) { return px(bodyToWorld(k, b)); });
    path(ctx, foot, true);
    if (S.test) { ctx.fillStyle = TEST_COLOUR; ctx.fill(); }
    else {
      ctx.fillStyle = 'rgba(44,160,44,0.22)'; ctx.fill();
      ctx.lineWidth = 2; ctx.strokeStyle = OBJECT; ctx.stroke();
    }
    var ox = cx(P[7 * k]), oy = cy(P[7 * k + 1]), head = px(bodyToWorld(k, [HEAD, 0, -HZ]));
    if (!S.test) {
      ctx.lineWidth = 2.2; ctx.strokeStyle = OBJECT;
      ctx.beginPath(); ctx.moveTo(ox, oy); ctx.lineTo(head[0], head[1]); ctx.stroke();
      ctx.beginPath(); ctx.arc(ox, oy, 2.5, 0, 2 * Math.PI); ctx.fillStyle = OBJECT; ctx.fill();
    }
    var rect = top.getBoundingClientRect();
    drawn = { tick: k, t: T[k], x: rect.left + window.scrollX + 1 + ox, y: rect.top + window.scrollY + 1 + oy,
              yaw: yawOf(quat(k)), test: S.test };
  }
  function hull(points) {  // convex hull, monotone chain
    var p = points.slice().sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
    function cross(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
    var lo = [], hi = [];
    p.forEach(function (q) { while (lo.length > 1 && cross(lo[lo.length - 2], lo[lo.length - 1], q) <= 0) lo.pop(); lo.push(q); });
    p.slice().reverse().forEach(function (q) { while (hi.length > 1 && cross(hi[hi.length - 2], hi[hi.length - 1], q) <= 0) hi.pop(); hi.push(q); });
    return lo.slice(0, -1).concat(hi.slice(0, -1));
  }
)deltaarray_page",
    R"deltaarray_page(  function drawSide(k) {  // a window along the direction of travel, following the object
    var ctx = h, W = 400, H = 230, c = [P[7 * k], P[7 * k + 1]], half = RADIUS + D.spacing;
    var s = (W - 20) / (2 * half), n = [-travel[1], travel[0]];
    var zTop = Math.max(zMax + D.tipRadius, P[7 * k + 2] + RADIUS * 0.3 + HZ) , zLow = zMin - D.tipRadius;
    var zMid = 0.5 * (zTop + zLow);
    function sx(p) { return W / 2 + ((p[0] - c[0]) * travel[0] + (p[1] - c[1]) * travel[1]) * s; }
    function sz(z) { return H / 2 - (z - zMid) * s; }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, W, H);
    ctx.strokeStyle = '#e4e7eb'; ctx.lineWidth = 1; ctx.fillStyle = '#9aa5b1'; ctx.font = '10px sans-serif';
    for (var zl = Math.ceil(zLow * 100) / 100 - 0.01; zl <= zTop + 0.02; zl += 0.01) {
      var y = sz(zl);
      if (y < 0 || y > H) continue;
      ctx.beginPath(); ctx.moveTo(0, y); ctx.lineTo(W, y); ctx.stroke();
      ctx.textAlign = 'right'; ctx.fillText((zl * 1000).toFixed(0) + ' mm', W - 3, y - 2); ctx.textAlign = 'left';
    }
    var m = 3 * N * k, r = Math.max(1.5, D.tipRadius * s), shown = 0;
    for (var t = 0; t < N; ++t) {  // the fingertips within the object's reach across the travel
      var p = [TIPS[m + 3 * t], TIPS[m + 3 * t + 1]];
      var across = Math.abs((p[0] - c[0]) * n[0] + (p[1] - c[1]) * n[1]);
      var along = Math.abs((p[0] - c[0]) * travel[0] + (p[1] - c[1]) * travel[1]);
      if (across > RADIUS + 0.5 * D.spacing || along > half) continue;
      ++shown;
      ctx.beginPath(); ctx.arc(sx(p), sz(TIPS[m + 3 * t + 2]), r, 0, 2 * Math.PI);
      ctx.fillStyle = heightColour(TIPS[m + 3 * t + 2]); ctx.globalAlpha = CONTACT[k * N + t] ? 1 : 0.55; ctx.fill();
      ctx.globalAlpha = 1;
      if (CONTACT[k * N + t]) { ctx.lineWidth = 2.2; ctx.strokeStyle = CONTACT_RING; ctx.stroke(); }
    }
    var corners = BOTTOM.concat(TOP).map(function (b) { var w = bodyToWorld(k, b); return [sx(w), sz(w[2])]; });
    path(ctx, hull(corners), true);
    ctx.fillStyle = 'rgba(44,160,44,0.35)'; ctx.fill(); ctx.lineWidth = 1.5; ctx.strokeStyle = OBJECT; ctx.stroke();
    document.getElementById('sideCaption').textContent = 'side view along the travel (' + (Math.atan2(travel[1], travel[0]) * 180 / Math.PI).toFixed(0) +
      '\u00b0): ' + shown + ' fingertips within reach, equal scales';
  }
  function fmt(v, d) { return v === null || v === undefined ? 'n/a' : v.toFixed(d); }
  function drawInfo(k) {
    document.getElementById('time').textContent = 't = ' + T[k].toFixed(2) + ' s \u00b7 tick ' + k + ' / ' + (F - 1);
    var st = document.getElementById('status');
    st.innerHTML = ''; st.appendChild(document.createTextNode('status '));
    var b = document.createElement('span'); b.className = D.status === 'ok' ? 'ok' : 'bad'; b.textContent = D.status; st.appendChild(b);
    document.getElementById('error').textContent = 'final error ' + (D.finalError === null ? 'n/a' : (D.finalError * 1000).toFixed(2) + ' mm = ' +
      (D.finalError / D.spacing).toFixed(3) + ' spacings') + (D.finalHeadingError === null ? '' : ', heading ' + fmt(D.finalHeadingError * 180 / Math.PI, 2) + '\u00b0');
    var q = quat(k);
    document.getElementById('pose').textContent = 'object (' + (P[7 * k] * 1000).toFixed(1) + ', ' + (P[7 * k + 1] * 1000).toFixed(1) + ') mm, ' +
      (yawOf(q) * 180 / Math.PI).toFixed(1) + '\u00b0, z ' + (P[7 * k + 2] * 1000).toFixed(1) + ' mm, tilt ' + (tiltOf(q) * 180 / Math.PI).toFixed(1) + '\u00b0';
    document.getElementById('contacts').textContent = CONTACTS[k] + ' of ' + N + ' fingertips touch the object' +
      (D.asleep.length ? ', ' + ASLEEPS[k] + ' parked by footprint activation' : '');
    var ft = frameTimeMs();
    document.getElementById('perf').textContent = ft.count >= 30 ? 'draw ' + ft.mean.toFixed(2) + ' ms (p95 ' + ft.p95.toFixed(2) + ' ms) over the last ' + ft.count + ' frames' : '';
  }
  function draw(k) {
    var t0 = performance.now();
    k = Math.max(0, Math.min(F - 1, k | 0));
    S.tick = k;
    drawTop(k); drawSide(k); drawInfo(k);
    document.getElementById('scrub').value = String(k);
    document.getElementById('play').innerHTML = S.playing ? '&#10074;&#10074;' : '&#9654;';
    if (drawCount++ > 0) drawTimes.push(performance.now() - t0);  // not the first (cold) one
    if (drawTimes.length > 120) drawTimes.shift();
    document.getElementById('replay-query').textContent = JSON.stringify(state());
  }
  function stats(a) {
    if (!a.length) return { count: 0, mean: 0, p95: 0, max: 0 };
    var s = a.slice().sort(function (x, y) { return x - y; });
    return { count: a.length, mean: a.reduce(function (x, y) { return x + y; }, 0) / a.length,
             p95: s[Math.min(s.length - 1, Math.ceil(0.95 * s.length) - 1)], max: s[s.length - 1] };
  }
  function frameTimeMs() { return stats(drawTimes); }

  // ---- playing ----------------------------------------------------------------------------
  function tickAt(time) {  // the last sample at or before time
    var lo = 0, hi = F - 1;
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (T[mid] <= time + 1e-9) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function frame(stamp) {
    if (!S.playing) return;
    if (lastFrameStamp !== null) {
      S.simTime += (stamp - lastFrameStamp) / 1000 * S.speed;
      S.played += (stamp - lastFrameStamp) / 1000;
    }
    lastFrameStamp = stamp;
    if (S.simTime >= T[F - 1]) { S.simTime = T[F - 1]; S.playing = false; }
    draw(tickAt(S.simTime));
    if (S.playing) requestAnimationFrame(frame);
  }
  function play() {
    if (S.playing) return;
    if (S.tick >= F - 1) S.tick = 0;
    S.simTime = T[S.tick]; S.played = 0; S.playing = true; lastFrameStamp = null;
    draw(S.tick);
    requestAnimationFrame(frame);
  }
  function pause() { S.playing = false; draw(S.tick); }
  function seek(k) { S.playing = false; draw(k); S.simTime = T[S.tick]; return state(); }
  function setSpeed(v) {
    var speeds = [0.25, 0.5, 1, 2, 4];
    S.speed = speeds.reduce(function (a, b) { return Math.abs(b - v) < Math.abs(a - v) ? b : a; });
    document.getElementById('speed').value = String(S.speed);
  }
  function state() {
    return { ready: true, frames: F, deltas: N, tick: S.tick, t: T[S.tick], simTime: S.simTime, played: S.played,
             playing: S.playing, speed: S.speed,
             showField: S.showField, showPath: S.showPath, test: S.test, object: drawn,
             contacts: CONTACTS[S.tick], asleep: ASLEEPS[S.tick], errors: window.replayErrors, frameTime: frameTimeMs() };
  }
  // n frames played through requestAnimationFrame, each timed from the callback to the end of
  // its drawing (the canvases flushed by reading a pixel back): what 60 frames per second needs.
  function measureFrames(n) {
    return new Promise(function (resolve) {
      var draws = [], gaps = [], last = null, k = 0, wasPlaying = S.playing;
      S.playing = false;
      function step(stamp) {
        var t0 = performance.now();
        draw(k); k = (k + 1) % F;
        g.getImageData(0, 0, 1, 1); h.getImageData(0, 0, 1, 1);
        draws.push(performance.now() - t0);
        if (last !== null) gaps.push(stamp - last);
        last = stamp;
        if (draws.length < n) requestAnimationFrame(step);
        else { resolve({ frames: draws.length, draw: stats(draws), interval: stats(gaps) }); if (wasPlaying) play(); }
      }
      requestAnimationFrame(step);
    });
  }

  // ---- controls ---------------------------------------------------------------------------
  var scrub = document.getElementById('scrub');
  scrub.max = String(F - 1);
  scrub.addEventListener('input', function () { seek(parseInt(scrub.value, 10)); });
  document.getElementById('play').addEventListener('click', function () { if (S.playing) pause(); else play(); });
  document.getElementById('back').addEventListener('click', function () { seek(S.tick - 1); });
  document.getElementById('fwd').addEventListener('click', function () { seek(S.tick + 1); });
  document.getElementById('speed').addEventListener('change', function (e) { setSpeed(parseFloat(e.target.value)); });
  var fieldBox = document.getElementById('showField'), pathBox = document.getElementById('showPath');
  fieldBox.disabled = FIELD.length === 0;
  fieldBox.addEventListener('change', function () { S.showField = fieldBox.checked; draw(S.tick); });
  pathBox.addEventListener('change', function () { S.showPath = pathBox.checked; draw(S.tick); });
  document.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'SELECT') return;
    var key = e.key, done = true;
    if (key === ' ' || key === 'Spacebar') { if (S.playing) pause(); else play(); }
    else if (key === 'ArrowRight') seek(S.tick + 1);
    else if (key === 'ArrowLeft') seek(S.tick - 1);
    else if (key === 'Home') seek(0);
    else if (key === 'End') seek(F - 1);
    else if (key === 'f' || key === 'F') { S.showField = !S.showField && FIELD.length > 0; fieldBox.checked = S.showField; draw(S.tick); }
    else if (key === '+' || key === '=') setSpeed(S.speed * 2);
    else if (key === '-' || key === '_') setSpeed(S.speed / 2);
    else done = false;
    if (done) e.preventDefault();
  });
  function applyHash() {  // #tick=K&speed=S&play&field=0&test
    var opts = {};
    location.hash.replace(/^#/, '').split('&').forEach(function (part) {
      if (!part) return;
      var kv = part.split('='); opts[decodeURIComponent(kv[0])] = kv.length > 1 ? decodeURIComponent(kv[1]) : '';
    });
    S.test = 'test' in opts;
    if ('speed' in opts) setSpeed(parseFloat(opts.speed) || 1);
    if ('field' in opts) { S.showField = opts.field !== '0' && FIELD.length > 0; fieldBox.checked = S.showField; }
    seek('tick' in opts ? parseInt(opts.tick, 10) || 0 : S.tick);
    if ('play' in opts) play();
  }
  window.addEventListener('hashchange', applyHash);
  window.addEventListener('resize', function () { layout(); draw(S.tick); });

  // ---- the legend and the exported query API -----------------------------------------------
  document.getElementById('title').textContent = D.title || 'deltaarray replay';
  var legend = document.getElementById('legend');
  function item(swatch, text) {
    var a = document.createElement('div'); a.className = 'sw'; a.style.cssText = swatch;
    var b = document.createElement('div'); b.textContent = text;
    legend.appendChild(a); legend.appendChild(b);
  }
  var ramp = document.createElement('div'); ramp.id = 'ramp';
  legend.appendChild(ramp);
  var rampText = document.createElement('div');
  rampText.textContent = 'fingertip height ' + (zMin * 1000).toFixed(1) + ' to ' + (zMax * 1000).toFixed(1) + ' mm';
  legend.appendChild(rampText);
  item('border: 2.5px solid ' + CONTACT_RING + '; border-radius: 50%', 'fingertip touching the object');
  item('background: rgba(44,160,44,0.22); border: 2px solid ' + OBJECT, 'object, heading line, path so far');
  item('border: 2px dashed ' + START, 'start');
  if (D.goal) item('border: 2px dotted ' + GOAL, D.goalHeading ? 'goal pose (x: its centre)' : 'goal position (x)');
  for (var p0 = 0; p0 < D.phases; ++p0) item('background: ' + GROUP_FILL[p0 % GROUP_FILL.length], 'phase group ' + p0);
  if (D.walls.length) item('background: #52606d', 'raised wall delta (' + D.walls.length + ')');
  if (D.parked.length) item('background: #c3cad3', 'parked by the fault mask (' + D.parked.length + ')');
  if (D.asleep.length) item('background: ' + ASLEEP_FILL, 'parked by footprint activation (now)');
  D.faults.forEach(function (kind) {
    if (kind.deltas.length) item('border: 2px ' + (kind.mark === 'dashed_ring' ? 'dashed ' : 'solid ') + kind.colour,
      kind.name + ' delta (' + kind.deltas.length + '; ' + MARK_WORDS[kind.mark] + ': ' + kind.meaning + ')');
  });
  if (FIELD.length) item('border-top: 2px solid #7b8794', 'field (' + (FIELD.length === F ? 'every tick' : 'fixed') + '), longest ' + (maxSpeed * 1000).toFixed(1) + ' mm/s');

  window.replay = {
    frames: F, deltas: N, times: T,
    seek: seek, play: play, pause: pause, setSpeed: setSpeed, state: state,
    objectPixel: function (k) { seek(k); return { x: drawn.x, y: drawn.y }; },
    worldToPixel: function (x, y) {
      var rect = top.getBoundingClientRect();
      return { x: rect.left + window.scrollX + 1 + cx(x), y: rect.top + window.scrollY + 1 + cy(y) };
    },
    scale: function () { return view.scale; },
    canvasRect: function () { var r = top.getBoundingClientRect(); return { left: r.left + window.scrollX, top: r.top + window.scrollY, width: r.width, height: r.height }; },
    frameTimeMs: frameTimeMs, measureFrames: measureFrames,
    // What the page decoded, for tests: fingertip i at tick k (m, and whether it touches) and
    // the field at delta i shown at tick k (m/s; null without a field).
    fingertip: function (k, i) {
      var m = 3 * (N * k + i);
      return { x: TIPS[m], y: TIPS[m + 1], z: TIPS[m + 2], touching: CONTACT[k * N + i] === 1 };
    },
    field: function (k, i) {
      if (!FIELD.length) return null;
      var f = FIELD[FIELD.length === F ? k : 0];
      return { x: f[2 * i], y: f[2 * i + 1] };
    }
  };
  layout();
  applyHash();
})();
</script>
)deltaarray_page",
};

/// Only on a page of several parts: the parts' overlay script.
inline constexpr const char* kReplayPageParts[] = {
    R"deltaarray_page(<script>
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
</script>
)deltaarray_page",
};

/// The page's end.
inline constexpr const char* kReplayPageEnd[] = {
    R"deltaarray_page(</body>
</html>
)deltaarray_page",
};

}  // namespace deltaarray::detail
