/* The compare view (#/compare/ID,ID,...): two or more jobs side by side: the spec fields that differ, every
   metric in one row per key (rows whose values differ marked), one time-series quantity of all jobs in one
   plot, and same-named images next to each other. */
"use strict";

/* {dotted key: leaf} of the numbers (or, with all, every non-object value) of a nested object. */
function flatLeaves(obj, all = false) {
  const out = {};
  const walk = (o, pre) => {
    for (const [k, v] of Object.entries(o || {})) {
      if (v && typeof v === "object" && !Array.isArray(v)) walk(v, pre + k + ".");
      else if (typeof v === "number" || (all && v !== undefined)) out[pre + k] = v;
    }
  };
  walk(obj, "");
  return out;
}

async function loadForCompare(id) {
  const job = await apiJSON(`/v1/jobs/${encodeURIComponent(id)}`).catch(() => null);
  if (!job) return { id, job: null };
  const [m, t, i] = await Promise.all([api(`/v1/jobs/${id}/metrics`), api(`/v1/jobs/${id}/timeseries`), api(`/v1/jobs/${id}/images`)]);
  return { id, job, metrics: m.ok ? await m.json() : null, ts: t.ok ? parseCSV(await t.text()) : null,
    images: i.ok ? (await i.json()).items : [] };
}

/* A table of `keys` by job: one column per job, rows whose values differ get class "differs". */
function sideBySide(runs, keys, cell, { id, unitOf: unit = () => "" }) {
  const shown = (v) => (v === undefined ? "—" : Array.isArray(v) ? v.map(fmtNum).join(", ") : v === null ? "blank" : fmtNum(v));
  return h("table", { class: "kv compare-table", id },
    h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "Quantity"), runs.map((r) => h("th", { scope: "col" },
      h("a", { href: `#/jobs/${r.id}` }, r.job?.title || r.id))), h("th", { scope: "col" }, "Unit"))),
    h("tbody", {}, keys.map((k) => {
      const values = runs.map((r) => cell(r, k));
      const differs = new Set(values.map((v) => JSON.stringify(v))).size > 1;
      return h("tr", { "data-key": k, class: differs ? "differs" : null }, h("th", { scope: "row" }, k),
        values.map((v) => h("td", { class: "num" }, shown(v))), h("td", { class: "unit" }, unit(k)));
    })));
}

async function compareView(main, ids) {
  const box = h("section", { class: "card", id: "compare" }, h("h2", {}, `Compare ${ids.length} jobs`));
  main.replaceChildren(h("p", {}, h("a", { href: "#/" }, "← All jobs")), box);
  if (ids.length < 2) { box.append(h("p", {}, "Pick two or more jobs in the job list to compare them.")); return; }
  const runs = await Promise.all(ids.map(loadForCompare));
  const missing = runs.filter((r) => !r.job).map((r) => r.id);
  if (missing.length) box.append(h("p", { class: "err" }, `Not found: ${missing.join(", ")}`));
  const found = runs.filter((r) => r.job).sort((a, b) => a.job.timings.created_at.localeCompare(b.job.timings.created_at));  // oldest first
  for (const r of found) { r.flatMetrics = flatLeaves(r.metrics); r.flatSpec = flatLeaves(r.job.spec, true); }
  const specKeys = [...new Set(found.flatMap((r) => Object.keys(r.flatSpec)))]
    .filter((k) => new Set(found.map((r) => JSON.stringify(r.flatSpec[k]))).size > 1);
  const metricKeys = [...new Set(found.flatMap((r) => Object.keys(r.flatMetrics)))];
  box.append(
    h("h3", {}, "Inputs that differ"),
    specKeys.length ? sideBySide(found, specKeys, (r, k) => r.flatSpec[k], { id: "compare-spec", unitOf: (k) => paramUnit(k) })
      : h("p", { class: "help" }, "The specs are the same."),
    h("h3", {}, "Metrics"), h("p", { class: "help" }, "Rows whose values differ are highlighted."),
    metricKeys.length ? sideBySide(found, metricKeys, (r, k) => r.flatMetrics[k], { id: "compare-metrics", unitOf: (k) => metricUnit(k.split(".").pop()) })
      : h("p", { class: "help" }, "None of these jobs has metrics yet."),
    comparePlot(found), compareImages(found));
}

/* One time-series column of every job in one plot, the column chosen from those the jobs share. */
function comparePlot(runs) {
  const withTs = runs.filter((r) => r.ts);
  const box = h("div", { id: "compare-plot" }, h("h3", {}, "Time series"));
  const cols = withTs.length ? withTs[0].ts.cols.filter((c) => c !== "time" && withTs.every((r) => r.ts.cols.includes(c))) : [];
  if (!cols.length) { box.append(h("p", { class: "help" }, "No shared time series.")); return box; }
  const sel = h("select", { id: "compare-column", "aria-label": "quantity to compare" }, cols.map((c) => h("option", { value: c }, c.replace(/_/g, " "))));
  const area = h("div");
  const draw = () => {
    const unit = seriesUnit(sel.value);
    area.replaceChildren();
    JetPlot.linePlot(area, { title: sel.value.replace(/_/g, " "), xLabel: "time", xUnit: "s", yLabel: sel.value.replace(/_/g, " "), yUnit: unit,
      series: withTs.map((r) => ({ name: r.job.title || r.id, x: r.ts.data.time, y: r.ts.data[sel.value] })) });
  };
  sel.addEventListener("change", draw);
  sel.value = ["impact_pressure", "kinetic_energy"].find((c) => cols.includes(c)) || cols[0];
  box.append(h("label", { for: "compare-column" }, "Quantity: "), sel, area);
  draw();
  return box;
}

/* Each image name any job has, as a row with that image of every job next to each other. */
function compareImages(runs) {
  const box = h("div", { id: "compare-images" }, h("h3", {}, "Images"));
  const names = [...new Set(runs.flatMap((r) => r.images.map((im) => im.name)))].sort();
  if (!names.length) box.append(h("p", { class: "help" }, "No images."));
  for (const name of names) {
    box.append(h("h4", {}, name), h("div", { class: "compare-row", style: `--n: ${runs.length}`, "data-image": name }, runs.map((r) => {
      const im = r.images.find((x) => x.name === name);
      return h("figure", {}, im ? imageElement(im) : h("p", { class: "help" }, "—"), h("figcaption", {}, r.job.title || r.id));
    })));
  }
  return box;
}
