/* Minimal SVG line plots: axes with ticks, labelled axes, several series told apart by dash pattern and
   marker as well as colour, and a legend. No dependencies. */
"use strict";
(function () {
  const NS = "http://www.w3.org/2000/svg";
  const STYLES = [
    { color: "#1f5fa8", dash: "", marker: "circle" },
    { color: "#b3401a", dash: "6 3", marker: "square" },
    { color: "#2c7a3a", dash: "2 3", marker: "triangle" },
    { color: "#6b3fa0", dash: "10 3 2 3", marker: "diamond" },
  ];

  function el(name, attrs, text) {
    const e = document.createElementNS(NS, name);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function niceTicks(lo, hi, n) {
    if (!(isFinite(lo) && isFinite(hi))) return [0, 1];
    if (lo === hi) { const d = Math.abs(lo) || 1; lo -= d * 0.5; hi += d * 0.5; }
    const span = hi - lo, raw = span / Math.max(1, n);
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
    const ticks = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push(Math.abs(t) < step * 1e-9 ? 0 : t);
    return ticks;
  }

  function fmt(v) {
    if (v === 0) return "0";
    const a = Math.abs(v);
    if (a >= 1e4 || a < 1e-3) return v.toExponential(1).replace("e+", "e");
    return String(Number(v.toPrecision(3)));
  }

  function marker(kind, x, y, color) {
    const s = 3.5;
    if (kind === "square") return el("rect", { x: x - s, y: y - s, width: 2 * s, height: 2 * s, fill: color });
    if (kind === "triangle") return el("polygon", { points: `${x},${y - s - 1} ${x - s},${y + s} ${x + s},${y + s}`, fill: color });
    if (kind === "diamond") return el("polygon", { points: `${x},${y - s - 1} ${x + s + 1},${y} ${x},${y + s + 1} ${x - s - 1},${y}`, fill: color });
    return el("circle", { cx: x, cy: y, r: s, fill: color });
  }

  /* linePlot(container, {title, xLabel, yLabel, series: [{name, x: [], y: []}], markers, xCategories}) */
  function linePlot(container, opt) {
    const W = 640, H = 340, m = { l: 70, r: 16, t: opt.title ? 28 : 12, b: 48 };
    const series = opt.series.filter((s) => s.x.length);
    const xs = series.flatMap((s) => s.x).filter(isFinite), ys = series.flatMap((s) => s.y).filter(isFinite);
    const fig = document.createElement("figure");
    fig.className = "plot";
    const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": opt.title || opt.yLabel, class: "plot-svg" });
    fig.appendChild(svg);
    if (!xs.length || !ys.length) {
      svg.appendChild(el("text", { x: W / 2, y: H / 2, "text-anchor": "middle" }, "no data"));
      container.appendChild(fig);
      return fig;
    }
    const xt = niceTicks(Math.min(...xs), Math.max(...xs), 6), yt = niceTicks(Math.min(...ys), Math.max(...ys), 5);
    const x0 = Math.min(xt[0], Math.min(...xs)), x1 = Math.max(xt[xt.length - 1], Math.max(...xs));
    const y0 = Math.min(yt[0], Math.min(...ys)), y1 = Math.max(yt[yt.length - 1], Math.max(...ys));
    const px = (v) => m.l + ((v - x0) / (x1 - x0 || 1)) * (W - m.l - m.r);
    const py = (v) => H - m.b - ((v - y0) / (y1 - y0 || 1)) * (H - m.t - m.b);
    if (opt.title) svg.appendChild(el("text", { x: W / 2, y: 18, "text-anchor": "middle", class: "plot-title" }, opt.title));
    const grid = el("g", { class: "grid" });
    for (const t of yt) {
      grid.appendChild(el("line", { x1: m.l, x2: W - m.r, y1: py(t), y2: py(t) }));
      svg.appendChild(el("text", { x: m.l - 6, y: py(t) + 4, "text-anchor": "end", class: "tick" }, fmt(t)));
    }
    for (const t of xt) {
      grid.appendChild(el("line", { x1: px(t), x2: px(t), y1: m.t, y2: H - m.b }));
      svg.appendChild(el("text", { x: px(t), y: H - m.b + 16, "text-anchor": "middle", class: "tick" }, fmt(t)));
    }
    svg.insertBefore(grid, svg.firstChild);
    svg.appendChild(el("rect", { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b, class: "frame" }));
    svg.appendChild(el("text", { x: (m.l + W - m.r) / 2, y: H - 8, "text-anchor": "middle", class: "axis-label" }, opt.xLabel || ""));
    svg.appendChild(el("text", { x: 14, y: (m.t + H - m.b) / 2, "text-anchor": "middle", class: "axis-label",
      transform: `rotate(-90 14 ${(m.t + H - m.b) / 2})` }, opt.yLabel || ""));
    series.forEach((s, i) => {
      const st = STYLES[i % STYLES.length];
      const pts = s.x.map((x, j) => [x, s.y[j]]).filter(([x, y]) => isFinite(x) && isFinite(y));
      const line = el("polyline", { points: pts.map(([x, y]) => `${px(x).toFixed(1)},${py(y).toFixed(1)}`).join(" "),
        fill: "none", stroke: st.color, "stroke-width": 2, "stroke-dasharray": st.dash, class: "series", "data-name": s.name });
      svg.appendChild(line);
      if (opt.markers || pts.length <= 30) {
        const step = Math.max(1, Math.ceil(pts.length / 12));
        pts.forEach(([x, y], j) => { if (opt.markers || j % step === 0) svg.appendChild(marker(st.marker, px(x), py(y), st.color)); });
      }
    });
    if (series.length > 1 || opt.legend) {
      const leg = document.createElement("figcaption");
      leg.className = "legend";
      series.forEach((s, i) => {
        const st = STYLES[i % STYLES.length];
        const item = document.createElement("span");
        const sw = el("svg", { width: 34, height: 12, "aria-hidden": "true" });
        sw.appendChild(el("line", { x1: 1, x2: 33, y1: 6, y2: 6, stroke: st.color, "stroke-width": 2, "stroke-dasharray": st.dash }));
        sw.appendChild(marker(st.marker, 17, 6, st.color));
        item.appendChild(sw);
        item.appendChild(document.createTextNode(" " + s.name));
        leg.appendChild(item);
      });
      fig.appendChild(leg);
    }
    container.appendChild(fig);
    return fig;
  }

  window.JetPlot = { linePlot };
})();
