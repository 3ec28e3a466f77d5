/* kneexo report page (report/kx_report.js): hand-written, no library.
** Reads the JSON element #kx-data written by kneexo (report/kx_report.c)
** and draws every canvas.kxfig.  Time series come as min/max buckets of
** b0 samples, 16-bit; a min/max pyramid is built from them here and each
** pixel column is drawn from its minimum to its maximum. */
(function () {
  'use strict';
  performance.mark('kx-script');
  var D = JSON.parse(document.getElementById('kx-data').textContent);
  var DPR = window.devicePixelRatio || 1;
  var M = { l: 64, r: 14, t: 12, b: 30 };   /* plot margins, CSS px */
  var pending = 0, allDrawn = false;

  function nice(lo, hi, n) {               /* tick values */
    var span = hi - lo;
    if (!(span > 0)) return [lo];
    var step = Math.pow(10, Math.floor(Math.log10(span / n)));
    var err = span / n / step;
    if (err >= 7.5) step *= 10; else if (err >= 3.5) step *= 5; else if (err >= 1.5) step *= 2;
    var t = [], v = Math.ceil(lo / step) * step;
    for (; v <= hi + step * 1e-9; v += step) t.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return t;
  }
  function fmt(v) {
    var a = Math.abs(v);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(2);
    return String(+v.toPrecision(6));
  }
  /* Every canvas's box, read in one pass before drawing (reading a box after
  ** resizing another canvas would lay the whole page out again each time);
  ** the style sheet fixes the boxes, so they hold until the window resizes. */
  function measureAll() {
    document.querySelectorAll('canvas.kxfig').forEach(function (cv) {
      cv.kxW = cv.clientWidth; cv.kxH = cv.clientHeight;
    });
  }
  function setup(cv) {                      /* size the canvas to its box */
    if (cv.kxW === undefined) measureAll();
    var w = Math.max(200, cv.kxW), h = Math.max(120, cv.kxH);
    if (cv.width !== Math.round(w * DPR) || cv.height !== Math.round(h * DPR)) {
      cv.width = Math.round(w * DPR); cv.height = Math.round(h * DPR);
    }
    var g = cv.getContext('2d');
    g.setTransform(DPR, 0, 0, DPR, 0, 0);
    g.fillStyle = '#fff'; g.fillRect(0, 0, w, h);
    return { g: g, w: w, h: h, pw: w - M.l - M.r, ph: h - M.t - M.b };
  }
  /* text clamped inside the canvas: never past its edge */
  function text(c, s, x, y, align) {
    var g = c.g, w = g.measureText(s).width;
    if (align === 'center') x -= w / 2; else if (align === 'right') x -= w;
    if (x + w > c.w - 2) x = c.w - 2 - w;
    if (x < 2) x = 2;
    g.textAlign = 'left'; g.fillText(s, x, y);
  }
  function axes(c, x0, x1, y0, y1, xunit, yunit) {
    var g = c.g;
    g.font = '11px "DejaVu Sans", Arial, sans-serif';
    g.strokeStyle = '#e9ecef'; g.fillStyle = '#444'; g.lineWidth = 1;
    if (x1 > x0) nice(x0, x1, Math.max(2, c.pw / 90)).forEach(function (v) {
      var x = M.l + (v - x0) / (x1 - x0) * c.pw;
      g.beginPath(); g.moveTo(x + 0.5, M.t); g.lineTo(x + 0.5, M.t + c.ph); g.stroke();
      text(c, fmt(v), x, M.t + c.ph + 13, 'center');
    });
    nice(y0, y1, Math.max(2, c.ph / 40)).forEach(function (v) {
      var y = M.t + (y1 - v) / (y1 - y0) * c.ph;
      g.beginPath(); g.moveTo(M.l, y + 0.5); g.lineTo(M.l + c.pw, y + 0.5); g.stroke();
      text(c, fmt(v), M.l - 4, y + 4, 'right');
    });
    g.strokeStyle = '#868e96';
    g.strokeRect(M.l + 0.5, M.t + 0.5, c.pw, c.ph);
    text(c, xunit, M.l + c.pw, M.t + c.ph + 26, 'right');
    g.save(); g.translate(11, M.t + c.ph / 2); g.rotate(-Math.PI / 2);
    g.textAlign = 'center'; g.fillText(yunit, 0, 0); g.restore();
  }
  function clip(c) {
    c.g.save(); c.g.beginPath(); c.g.rect(M.l, M.t, c.pw, c.ph); c.g.clip();
  }
  function marks(c, x0, x1, withText) {     /* phase starts, stops, control */
    var g = c.g, lastEnd = -1e9, row = 0;
    (D.marks || []).forEach(function (m) {
      if (m.t < x0 || m.t > x1) return;
      var x = M.l + (m.t - x0) / (x1 - x0) * c.pw;
      g.save();
      g.strokeStyle = m.kind === 'safety_stop' ? '#c92a2a' : m.kind === 'control' ? '#e67700' : '#868e96';
      g.setLineDash(m.kind === 'phase_start' || m.kind === 'rest_start' ? [4, 3] : []);
      g.lineWidth = m.kind === 'safety_stop' ? 2 : 1;
      g.beginPath(); g.moveTo(x + 0.5, M.t); g.lineTo(x + 0.5, M.t + c.ph); g.stroke();
      g.restore();
      if (withText && m.kind !== 'rest_start') {
        g.fillStyle = g.strokeStyle = m.kind === 'safety_stop' ? '#c92a2a' : '#555';
        var s = m.text.length > 40 ? m.text.slice(0, 39) + '…' : m.text;
        row = x + 3 < lastEnd && row < 3 ? row + 1 : 0;   /* labels that would overlap go lower */
        text(c, s, x + 3, M.t + 11 + 12 * row);
        lastEnd = Math.max(lastEnd, x + 3 + g.measureText(s).width + 4);
      }
    });
  }
  function done(cv) { cv.setAttribute('data-drawn', '1'); }

  /* ---------------- time series ---------------- */
  function decode(s) {
    var bin = atob(s.d), n = s.n, mn = new Float32Array(n), mx = new Float32Array(n);
    for (var k = 0; k < n; k++) {
      var i = 4 * k;
      var a = (bin.charCodeAt(i) | bin.charCodeAt(i + 1) << 8) << 16 >> 16;
      var b = (bin.charCodeAt(i + 2) | bin.charCodeAt(i + 3) << 8) << 16 >> 16;
      mn[k] = a === -32768 ? NaN : s.lo + s.sc * (a + 32767);
      mx[k] = b === -32768 ? NaN : s.lo + s.sc * (b + 32767);
    }
    var lv = [{ b: s.b0, mn: mn, mx: mx }];          /* the pyramid */
    while (lv[lv.length - 1].mn.length > 256) {
      var p = lv[lv.length - 1], m = Math.ceil(p.mn.length / 2);
      var q = { b: p.b * 2, mn: new Float32Array(m), mx: new Float32Array(m) };
      for (var j = 0; j < m; j++) {
        var a0 = p.mn[2 * j], a1 = 2 * j + 1 < p.mn.length ? p.mn[2 * j + 1] : a0;
        var b0 = p.mx[2 * j], b1 = 2 * j + 1 < p.mx.length ? p.mx[2 * j + 1] : b0;
        q.mn[j] = a0 < a1 || a1 !== a1 ? a0 : a1;
        q.mx[j] = b0 > b1 || b1 !== b1 ? b0 : b1;
      }
      lv.push(q);
    }
    s.lv = lv; s.on = true;
    var lo = Infinity, hi = -Infinity, top = lv[lv.length - 1];
    for (k = 0; k < top.mn.length; k++) {
      if (top.mn[k] < lo) lo = top.mn[k];
      if (top.mx[k] > hi) hi = top.mx[k];
    }
    s.min = lo; s.max = hi;
  }
  var view = null;
  function tsRange(f, x0, x1) {             /* y range of the visible data */
    var lo = Infinity, hi = -Infinity;
    f.s.forEach(function (i) {
      var s = D.series[i];
      if (!s.on) return;
      if (x0 <= D.t0 && x1 >= D.t1) { lo = Math.min(lo, s.min); hi = Math.max(hi, s.max); return; }
      var L = s.lv[0], k0 = Math.max(0, Math.floor((x0 - D.t0) / D.dt / L.b)),
          k1 = Math.min(L.mn.length - 1, Math.ceil((x1 - D.t0) / D.dt / L.b));
      var step = Math.max(1, Math.floor((k1 - k0) / 4000)), li = 0;
      while (li + 1 < s.lv.length && s.lv[li].b < step * L.b) li++;
      var P = s.lv[li], r = P.b / L.b;
      for (var k = Math.floor(k0 / r); k <= Math.min(P.mn.length - 1, Math.ceil(k1 / r)); k++) {
        if (P.mn[k] < lo) lo = P.mn[k];
        if (P.mx[k] > hi) hi = P.mx[k];
      }
    });
    (f.lim || []).forEach(function (v) { if (f.showLim) { lo = Math.min(lo, v); hi = Math.max(hi, v); } });
    if (!(lo <= hi)) { lo = 0; hi = 1; }
    var pad = (hi - lo) * 0.06 || Math.abs(hi) * 0.1 || 1;
    return [lo - pad, hi + pad];
  }
  function drawSeries(c, s, x0, x1, y0, y1) {
    var g = c.g, spp = (x1 - x0) / D.dt / c.pw;      /* samples per pixel */
    var li = 0;
    while (li + 1 < s.lv.length && s.lv[li + 1].b <= spp) li++;
    var L = s.lv[li], bt = L.b * D.dt;
    var k0 = Math.max(0, Math.floor((x0 - D.t0) / bt) - 1),
        k1 = Math.min(L.mn.length - 1, Math.ceil((x1 - D.t0) / bt) + 1);
    function Y(v) { return M.t + (y1 - v) / (y1 - y0) * c.ph; }
    g.strokeStyle = s.color; g.lineWidth = 1.2;
    g.beginPath();
    var pen = false;
    if (L.b > spp) {                         /* zoomed in past the buckets */
      for (var k = k0; k <= k1; k++) {
        var v0 = L.mn[k], v1 = L.mx[k];
        if (v0 !== v0) { pen = false; continue; }
        var xa = M.l + (D.t0 + k * bt - x0) / (x1 - x0) * c.pw,
            xb = M.l + (D.t0 + (k + 1) * bt - x0) / (x1 - x0) * c.pw;
        if (L.b === 1) {
          if (pen) g.lineTo(xa, Y(v0)); else g.moveTo(xa, Y(v0));
        } else {                             /* a bucket: its min..max at its middle */
          var xc = (xa + xb) / 2;
          if (pen) g.lineTo(xc, Y(v1)); else g.moveTo(xc, Y(v1));
          g.lineTo(xc, Y(v0));
        }
        pen = true;
      }
      g.stroke();
      return;
    }
    /* one column per pixel: the min and max of the buckets in it */
    var cols = Math.ceil(c.pw) + 1, cmn = new Float64Array(cols), cmx = new Float64Array(cols);
    cmn.fill(Infinity); cmx.fill(-Infinity);
    for (k = k0; k <= k1; k++) {
      if (L.mn[k] !== L.mn[k]) continue;
      var px = Math.floor((D.t0 + (k + 0.5) * bt - x0) / (x1 - x0) * c.pw);
      if (px < 0 || px >= cols) continue;
      if (L.mn[k] < cmn[px]) cmn[px] = L.mn[k];
      if (L.mx[k] > cmx[px]) cmx[px] = L.mx[k];
    }
    for (var x = 0; x < cols; x++) {
      if (!(cmn[x] <= cmx[x])) { pen = false; continue; }
      var ya = Y(cmx[x]), yb = Y(cmn[x]);
      if (yb - ya < 1) { ya -= 0.5; yb += 0.5; }
      if (pen) g.lineTo(M.l + x + 0.5, ya); else g.moveTo(M.l + x + 0.5, ya);
      g.lineTo(M.l + x + 0.5, yb);
      pen = true;
    }
    g.stroke();
  }
  function drawTs(cv) {
    var f = D.tfigs[+cv.getAttribute('data-i')], c = setup(cv);
    var x0 = view[0], x1 = view[1];
    f.showLim = true;
    var yr = tsRange(f, x0, x1);
    axes(c, x0, x1, yr[0], yr[1], 't (s)', f.unit);
    clip(c);
    (f.lim || []).forEach(function (v) {
      var y = M.t + (yr[1] - v) / (yr[1] - yr[0]) * c.ph;
      c.g.save(); c.g.strokeStyle = '#c92a2a'; c.g.setLineDash([6, 4]);
      c.g.beginPath(); c.g.moveTo(M.l, y); c.g.lineTo(M.l + c.pw, y); c.g.stroke(); c.g.restore();
    });
    marks(c, x0, x1, false);
    f.s.forEach(function (i) { if (D.series[i].on) drawSeries(c, D.series[i], x0, x1, yr[0], yr[1]); });
    if (cv.hoverT !== undefined && cv.hoverT >= x0 && cv.hoverT <= x1) {
      var hx = M.l + (cv.hoverT - x0) / (x1 - x0) * c.pw;
      c.g.strokeStyle = '#000'; c.g.beginPath(); c.g.moveTo(hx + 0.5, M.t); c.g.lineTo(hx + 0.5, M.t + c.ph); c.g.stroke();
    }
    c.g.restore();
    marks(c, x0, x1, true);
    cv.yr = yr; cv.pw = c.pw;
    done(cv);
  }
  function valueAt(s, t) {
    var L = s.lv[0], k = Math.floor((t - D.t0) / D.dt / L.b);
    if (k < 0 || k >= L.mn.length) return '';
    var a = L.mn[k], b = L.mx[k];
    if (a !== a) return 'nan';
    return a === b ? fmt(a) : fmt(a) + ' … ' + fmt(b);
  }
  var tip = null, raf = 0;
  function redrawTs() {
    if (raf) return;
    raf = requestAnimationFrame(function () {
      raf = 0;
      document.querySelectorAll('canvas.kxfig[data-kind=ts]').forEach(drawTs);
      var v = document.getElementById('kx-view');
      if (v) v.textContent = fmt(view[0]) + ' – ' + fmt(view[1]) + ' s';
    });
  }
  function zoom(f, tc) {
    var span = (view[1] - view[0]) * f, full = D.t1 - D.t0;
    var minSpan = Math.max(D.dt * 8, 1e-6);
    if (span > full) span = full;
    if (span < minSpan) span = minSpan;
    if (tc === undefined) tc = (view[0] + view[1]) / 2;
    var a = tc - (tc - view[0]) * span / (view[1] - view[0]);
    if (a < D.t0) a = D.t0;
    if (a + span > D.t1) a = D.t1 - span;
    view = [a, a + span];
    redrawTs();
  }
  function tAt(cv, ev) {
    var r = cv.getBoundingClientRect();
    return view[0] + (ev.clientX - r.left - M.l) / cv.pw * (view[1] - view[0]);
  }
  function initTs() {
    if (!D.series) return;
    D.series.forEach(decode);
    view = [D.t0, D.t1];
    document.querySelectorAll('.legend').forEach(function (lg) {
      var f = D.tfigs[+lg.getAttribute('data-fig')];
      f.s.forEach(function (i) {
        var s = D.series[i], sp = document.createElement('span');
        sp.innerHTML = '<i></i>';
        sp.firstChild.style.background = s.color;
        sp.appendChild(document.createTextNode(s.label + ' (' + s.id + ')'));
        sp.onclick = function () { s.on = !s.on; sp.className = s.on ? '' : 'off'; redrawTs(); };
        lg.appendChild(sp);
      });
    });
    tip = document.createElement('div'); tip.id = 'kx-tip'; document.body.appendChild(tip);
    document.querySelectorAll('canvas.kxfig[data-kind=ts]').forEach(function (cv) {
      var drag = null;
      cv.addEventListener('wheel', function (ev) {
        ev.preventDefault(); zoom(ev.deltaY < 0 ? 0.8 : 1.25, tAt(cv, ev));
      }, { passive: false });
      cv.addEventListener('mousedown', function (ev) { drag = { x: ev.clientX, v: view.slice() }; });
      window.addEventListener('mouseup', function () { drag = null; });
      cv.addEventListener('mousemove', function (ev) {
        var t = tAt(cv, ev);
        if (drag) {
          var dt = -(ev.clientX - drag.x) / cv.pw * (drag.v[1] - drag.v[0]);
          var a = Math.min(Math.max(drag.v[0] + dt, D.t0), D.t1 - (drag.v[1] - drag.v[0]));
          view = [a, a + drag.v[1] - drag.v[0]];
        }
        document.querySelectorAll('canvas.kxfig[data-kind=ts]').forEach(function (o) { o.hoverT = t; });
        var f = D.tfigs[+cv.getAttribute('data-i')], lines = ['t = ' + fmt(t) + ' s'];
        f.s.forEach(function (i) { var s = D.series[i]; if (s.on) lines.push(s.label + ': ' + valueAt(s, t) + ' ' + s.unit); });
        tip.textContent = lines.join('\n');
        tip.style.display = 'block';
        tip.style.left = Math.min(ev.clientX + 14, window.innerWidth - tip.offsetWidth - 4) + 'px';
        tip.style.top = (ev.clientY + 14) + 'px';
        redrawTs();
      });
      cv.addEventListener('mouseleave', function () { tip.style.display = 'none'; });
      cv.addEventListener('dblclick', function () { view = [D.t0, D.t1]; redrawTs(); });
    });
    var b;
    if ((b = document.getElementById('kx-zin'))) b.onclick = function () { zoom(0.5); };
    if ((b = document.getElementById('kx-zout'))) b.onclick = function () { zoom(2); };
    if ((b = document.getElementById('kx-zall'))) b.onclick = function () { view = [D.t0, D.t1]; redrawTs(); };
  }

  /* ---------------- per cycle ---------------- */
  function band(c, mean, sd, lo, hi, color, alpha) {
    var g = c.g, n = mean.length;
    function X(i) { return M.l + i / (n - 1) * c.pw; }
    function Y(v) { return M.t + (hi - v) / (hi - lo) * c.ph; }
    if (sd) {
      g.globalAlpha = alpha; g.fillStyle = color; g.beginPath();
      for (var i = 0; i < n; i++) g.lineTo(X(i), Y(mean[i] + sd[i]));
      for (i = n - 1; i >= 0; i--) g.lineTo(X(i), Y(mean[i] - sd[i]));
      g.closePath(); g.fill(); g.globalAlpha = 1;
    }
    g.strokeStyle = color; g.lineWidth = 1.5; g.beginPath();
    for (i = 0; i < n; i++) { if (i) g.lineTo(X(i), Y(mean[i])); else g.moveTo(X(i), Y(mean[i])); }
    g.stroke();
  }
  function cycPhase() {
    var s = document.getElementById('kx-cyc-phase');
    return s ? +s.value : 0;
  }
  function drawCyc(cv) {
    var f = D.cyc.figs[+cv.getAttribute('data-i')], c = setup(cv), p = f.ph[cycPhase()];
    axes(c, 0, 100, f.lo, f.hi, '% of gait cycle', f.unit);
    clip(c);
    if (p) {
      if (p.image && p.image.complete && p.image.naturalWidth) {
        c.g.imageSmoothingEnabled = true;
        c.g.drawImage(p.image, M.l, M.t, c.pw, c.ph);
      }
      band(c, p.mean, p.sd, f.lo, f.hi, '#d9480f', 0.22);
    }
    c.g.restore();
    c.g.fillStyle = '#222';
    if (p) text(c, 'n = ' + p.n + ' cycles', M.l + c.pw - 4, M.t + 12, 'right');
    else text(c, 'no full cycle in this phase', M.l + 8, M.t + 16);
    done(cv);
  }
  function initCyc() {
    if (!D.cyc) return;
    /* an overlay that loads redraws its own figure, when its phase is shown
    ** (redrawing every figure at each of the F x P loads took 0.8-1.7 s of
    ** the 45-minute session's page) */
    D.cyc.figs.forEach(function (f, k) {
      f.ph.forEach(function (p, ph) {
        if (!p || !p.img) return;
        p.image = new Image();
        pending++;
        p.image.onload = p.image.onerror = function () {
          pending--;
          var cv = document.querySelector('canvas.kxfig[data-kind=cyc][data-i="' + k + '"]');
          if (cv && ph === cycPhase()) drawCyc(cv);
          finish();
        };
        p.image.src = p.img;
      });
    });
    var s = document.getElementById('kx-cyc-phase');
    if (s) s.onchange = function () { drawKind('cyc'); };
  }

  /* ---------------- trends ---------------- */
  function drawTrend(cv) {
    var f = D.trend.f[+cv.getAttribute('data-i')], c = setup(cv), t = D.trend.t;
    var lo = Infinity, hi = -Infinity;
    f.y.forEach(function (v) { if (v < lo) lo = v; if (v > hi) hi = v; });
    if (!(lo <= hi)) { lo = 0; hi = 1; }
    var pad = (hi - lo) * 0.08 || Math.abs(hi) * 0.1 || 1;
    lo -= pad; hi += pad;
    axes(c, D.t0, D.t1, lo, hi, 't (s)', f.unit);
    clip(c);
    marks(c, D.t0, D.t1, false);
    var g = c.g, r = t.length > 400 ? 1.2 : 2.2;
    g.fillStyle = '#1f5fa8';
    for (var i = 0; i < t.length; i++) {
      var x = M.l + (t[i] - D.t0) / (D.t1 - D.t0) * c.pw, y = M.t + (hi - f.y[i]) / (hi - lo) * c.ph;
      g.fillRect(x - r, y - r, 2 * r, 2 * r);
    }
    g.restore();
    marks(c, D.t0, D.t1, true);
    done(cv);
  }

  /* ---------------- comparison and history ---------------- */
  function drawCmp(cv) {
    var f = D.cmp.figs[+cv.getAttribute('data-i')], c = setup(cv);
    var sel = document.getElementById('kx-cmp-phase'), p = f.ph[sel ? +sel.value : 0];
    axes(c, 0, 100, f.lo, f.hi, '% of gait cycle', f.unit);
    clip(c);
    var y = M.t + 12, labels = [];
    p.forEach(function (r, i) {
      if (!r) { labels.push([D.runs[i].label + ': no full cycle', D.runs[i].color]); return; }
      band(c, r.mean, r.sd, f.lo, f.hi, D.runs[i].color, 0.15);
      labels.push([D.runs[i].label + ' (n = ' + r.n + ')', D.runs[i].color]);
    });
    c.g.restore();
    labels.forEach(function (l) { c.g.fillStyle = l[1]; text(c, l[0], M.l + c.pw - 4, y, 'right'); y += 13; });
    done(cv);
  }
  function drawHist(cv) {
    var f = D.hist.figs[+cv.getAttribute('data-i')], c = setup(cv), n = f.y.length;
    var lo = Infinity, hi = -Infinity;
    f.y.forEach(function (v) { if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); } });
    if (!(lo <= hi)) { lo = 0; hi = 1; }
    var pad = (hi - lo) * 0.1 || Math.abs(hi) * 0.1 || 1;
    lo -= pad; hi += pad;
    axes(c, 0.5, n + 0.5, lo, hi, 'session #', f.unit);
    var g = c.g;
    g.strokeStyle = g.fillStyle = '#1f5fa8'; g.lineWidth = 1.5; g.beginPath();
    f.y.forEach(function (v, i) {
      if (v === null) return;
      var x = M.l + (i + 0.5) / n * c.pw, y = M.t + (hi - v) / (hi - lo) * c.ph;
      if (i) g.lineTo(x, y); else g.moveTo(x, y);
    });
    g.stroke();
    f.y.forEach(function (v, i) {
      if (v === null) return;
      var x = M.l + (i + 0.5) / n * c.pw, y = M.t + (hi - v) / (hi - lo) * c.ph;
      g.fillRect(x - 3, y - 3, 6, 6);
    });
    done(cv);
  }

  /* ---------------- a study: a figure against each factor ---------------- */
  function figSel() {
    var sel = document.getElementById('kx-fig');
    return D.figs[sel ? +sel.value : 0];
  }
  function drawScatter(cv) {
    var k = D.keys[+cv.getAttribute('data-i')], f = figSel(), c = setup(cv), n = D.id.length;
    var x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity, i;
    var cats = k.cats;
    for (i = 0; i < n; i++) {
      var x = k.x[i], y = f.y[i];
      if (x === null || y === null) continue;
      if (x < x0) x0 = x; if (x > x1) x1 = x;
      if (y < y0) y0 = y; if (y > y1) y1 = y;
    }
    if (cats) { x0 = -0.5; x1 = cats.length - 0.5; }
    if (!(x0 <= x1)) { x0 = 0; x1 = 1; }
    if (!(y0 <= y1)) { y0 = 0; y1 = 1; }
    var px = (x1 - x0) * 0.06 || Math.abs(x1) * 0.1 || 1, py = (y1 - y0) * 0.08 || Math.abs(y1) * 0.1 || 1;
    if (!cats) { x0 -= px; x1 += px; }
    y0 -= py; y1 += py;
    axes(c, cats ? 0 : x0, cats ? 0 : x1, y0, y1, k.key, f.unit);
    var g = c.g;
    if (cats) {                             /* category labels under the axis */
      g.fillStyle = '#444';
      cats.forEach(function (s, j) {
        text(c, s.length > 18 ? s.slice(0, 17) + '…' : s, M.l + (j + 0.5) / cats.length * c.pw,
             M.t + c.ph + 13, 'center');
      });
    }
    clip(c);
    var r = n > 2000 ? 1.5 : n > 300 ? 2.2 : 3.2, pts = [];
    /* the mean of the complete runs per value when values repeat (a grid), a grey line */
    var by = {}, xs = [];
    for (i = 0; i < n; i++) {
      if (k.x[i] === null || f.y[i] === null || D.st[i] !== 'c') continue;
      var key = String(k.x[i]);
      if (!by[key]) { by[key] = { x: k.x[i], s: 0, m: 0 }; xs.push(by[key]); }
      by[key].s += f.y[i]; by[key].m++;
    }
    function X(v) { return M.l + (v - x0) / (x1 - x0) * c.pw; }
    function Y(v) { return M.t + (y1 - v) / (y1 - y0) * c.ph; }
    if (xs.length > 1 && xs.length * 2 <= n && !cats) {
      xs.sort(function (a, b) { return a.x - b.x; });
      g.strokeStyle = '#adb5bd'; g.lineWidth = 1.5; g.beginPath();
      xs.forEach(function (p, j) {
        var xx = X(p.x), yy = Y(p.s / p.m);
        if (j) g.lineTo(xx, yy); else g.moveTo(xx, yy);
      });
      g.stroke();
    }
    for (i = 0; i < n; i++) {
      if (k.x[i] === null || f.y[i] === null) continue;
      var sx = X(k.x[i]), sy = Y(f.y[i]);
      g.fillStyle = D.st[i] === 's' ? '#c92a2a' : D.st[i] === 'c' ? '#1f5fa8' : '#868e96';
      g.fillRect(sx - r, sy - r, 2 * r, 2 * r);
      pts.push([sx, sy, i]);
    }
    g.restore();
    cv.pts = pts;
    cv.setAttribute('data-points', String(pts.length));
    done(cv);
  }
  function initScatter() {
    if (D.kind !== 'study') return;
    var s = document.getElementById('kx-fig');
    function names() {
      var f = figSel();
      document.querySelectorAll('.kx-figname').forEach(function (e) { e.textContent = f.label; });
    }
    if (s) s.onchange = function () { names(); drawKind('scatter'); };
    names();
    tip = document.createElement('div'); tip.id = 'kx-tip'; document.body.appendChild(tip);
    document.querySelectorAll('canvas.kxfig[data-kind=scatter]').forEach(function (cv) {
      cv.addEventListener('mousemove', function (ev) {
        var b = cv.getBoundingClientRect(), mx = ev.clientX - b.left, my = ev.clientY - b.top;
        var best = null, bd = 100;
        (cv.pts || []).forEach(function (p) {
          var d = (p[0] - mx) * (p[0] - mx) + (p[1] - my) * (p[1] - my);
          if (d < bd) { bd = d; best = p[2]; }
        });
        if (best === null) { tip.style.display = 'none'; return; }
        var f = figSel(), st = { c: 'complete', s: 'stopped', f: 'failed', p: 'not run' }[D.st[best]];
        var lines = ['variant ' + D.id[best] + ' (' + st + ')', D.runs[best]];
        D.keys.forEach(function (k) { lines.push(k.key + ' = ' + (k.cats ? k.cats[k.x[best]] : fmt(k.x[best]))); });
        lines.push(f.name + ' = ' + fmt(f.y[best]));
        tip.textContent = lines.join('\n');
        tip.style.display = 'block';
        tip.style.left = Math.min(ev.clientX + 14, window.innerWidth - tip.offsetWidth - 4) + 'px';
        tip.style.top = (ev.clientY + 14) + 'px';
      });
      cv.addEventListener('mouseleave', function () { tip.style.display = 'none'; });
    });
  }

  var drawers = { ts: drawTs, cyc: drawCyc, trend: drawTrend, cmpcyc: drawCmp, hist: drawHist,
                  scatter: drawScatter };
  function drawKind(k) {
    document.querySelectorAll('canvas.kxfig[data-kind=' + k + ']').forEach(drawers[k]);
  }
  function finish() {
    if (allDrawn || pending > 0) return;
    allDrawn = true;
    performance.mark('kx-drawn');
    performance.measure('kx-load', 'kx-head', 'kx-drawn');
    document.body.setAttribute('data-kx-drawn', '1');
  }
  function drawAll() { measureAll(); Object.keys(drawers).forEach(drawKind); }

  initTs();
  initCyc();
  initScatter();
  var s = document.getElementById('kx-cmp-phase');
  if (s) s.onchange = function () { drawKind('cmpcyc'); };
  drawAll();
  var rt = 0;
  window.addEventListener('resize', function () { clearTimeout(rt); rt = setTimeout(drawAll, 100); });
  finish();
})();
