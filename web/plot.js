/* Line plots drawn by the vendored uPlot (web/vendor/uplot, MIT): labelled axes, several series told apart
   by dash pattern and point marker as well as colour, a legend that shows the values under the cursor,
   drag to zoom and double-click to zoom out. Series with different x values are merged by uPlot.join. */
"use strict";
(function () {
  const STYLES = [
    { color: "#1f5fa8", dash: [] },
    { color: "#b3401a", dash: [6, 3] },
    { color: "#2c7a3a", dash: [2, 3] },
    { color: "#6b3fa0", dash: [10, 3, 2, 3] },
    { color: "#8a6d00", dash: [4, 2, 4, 6] },
  ];
  const HEIGHT = 320;

  function fmt(v) {
    if (v === null || v === undefined || !isFinite(v)) return "—";
    if (v === 0) return "0";
    const a = Math.abs(v);
    if (a >= 1e4 || a < 1e-3) return v.toExponential(2).replace("e+", "e");
    return String(Number(v.toPrecision(4)));
  }

  /* [x, y] sorted by x with non-finite pairs dropped: the table uPlot.join expects. */
  function table(s) {
    const pts = s.x.map((x, j) => [x, s.y[j]]).filter(([x, y]) => isFinite(x) && isFinite(y)).sort((a, b) => a[0] - b[0]);
    return [pts.map((p) => p[0]), pts.map((p) => p[1])];
  }

  /* The data of `series` on `axis` ("x" or "y") rescaled to the readable unit of SI unit `si` (units.js),
     and the axis label with that unit. */
  function scaled(series, axis, si, label) {
    const f = readableFactor(si, series.flatMap((s) => s[axis]));
    return { f, label: `${label || ""}${si ? ` [${unitName(si, f)}]` : ""}` };
  }

  /* linePlot(container, {title, xLabel, xUnit, yLabel, yUnit, series: [{name, x: [], y: []}], markers}) ->
     the <figure>; values are SI in xUnit/yUnit and drawn in the readable unit (40 µs, 30 MPa).
     figure.uplot is the chart and figure.dataset.points the number of points of the first series. */
  function linePlot(container, options) {
    const sx = scaled(options.series, "x", options.xUnit, options.xLabel), sy = scaled(options.series, "y", options.yUnit, options.yLabel);
    const opt = Object.assign({}, options, { xLabel: sx.label, yLabel: sy.label,
      series: options.series.map((s) => ({ name: s.name, x: s.x.map((v) => v / sx.f), y: s.y.map((v) => v / sy.f) })) });
    const fig = document.createElement("figure");
    fig.className = "plot";
    fig.setAttribute("role", "img");
    fig.setAttribute("aria-label", opt.title || opt.yLabel || "plot");
    const parts = opt.series.map((s) => ({ name: s.name, t: table(s) })).filter((p) => p.t[0].length);
    const tables = parts.map((p) => p.t);
    container.appendChild(fig);
    if (!tables.length) { fig.append(Object.assign(document.createElement("p"), { className: "help", textContent: "No data to plot." })); return fig; }
    const many = tables.reduce((n, t) => Math.max(n, t[0].length), 0);
    const data = tables.length === 1 ? tables[0] : uPlot.join(tables);
    const series = [{ label: opt.xLabel || "x", value: (u, v) => fmt(v) }, ...parts.map((s, i) => {
      const st = STYLES[i % STYLES.length];
      return { label: s.name, stroke: st.color, dash: st.dash, width: 2, spanGaps: true, value: (u, v) => fmt(v),
        points: { show: opt.markers || many <= 30, size: 7, fill: st.color } };
    })];
    const axis = (label) => ({ label, values: (u, ticks) => ticks.map(fmt), grid: { stroke: "#eaeef2" }, ticks: { stroke: "#8c959f" } });
    const chart = new uPlot({
      title: opt.title, width: Math.max(300, container.clientWidth || 640), height: HEIGHT,
      scales: { x: { time: false } }, series,
      axes: [axis(opt.xLabel || ""), Object.assign(axis(opt.yLabel || ""), { size: 70 })],
      cursor: { drag: { x: true, y: false } },
      legend: { live: true },
    }, data, fig);
    fig.uplot = chart;
    fig.dataset.points = String(tables[0][0].length);
    fig.append(Object.assign(document.createElement("figcaption"), { className: "help",
      textContent: "Hover for values; drag across the plot to zoom in, double-click to zoom out." }));
    let shown = false;   // the figure is often built before it is put on the page
    const resize = new ResizeObserver(() => {
      if (fig.isConnected) shown = true;
      else if (shown) { resize.disconnect(); chart.destroy(); return; }   // taken off the page by a redraw
      if (fig.clientWidth) chart.setSize({ width: Math.min(fig.clientWidth, 900), height: HEIGHT });
    });
    resize.observe(fig);
    return fig;
  }

  window.JetPlot = { linePlot, fmt };
})();
