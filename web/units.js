/* Display units of the form. The API takes SI; a field whose SI unit has scaled forms (m, s, Pa) gets a
   unit selector, its value is shown in the unit that keeps it readable (40 µs, not 0.00004 s) and read
   back in SI. The factor in use is the input's data-factor (SI per displayed unit). */
"use strict";

const UNIT_SCALES = {
  m: [["µm", 1e-6], ["mm", 1e-3], ["m", 1]],
  s: [["µs", 1e-6], ["ms", 1e-3], ["s", 1]],
  Pa: [["Pa", 1], ["kPa", 1e3], ["MPa", 1e6], ["GPa", 1e9]],
};

/* Round away binary noise (40 * 1e-6 is 4.0000000000000003e-5). */
function tidy(x) { return Number(x.toPrecision(12)); }

/* The SI unit named in a schema description ("Lattice spacing dx [m]"); "" when dimensionless. */
function unitOf(description) {
  const m = (description || "").match(/\[([^\]]+)\]/);
  return m && m[1] !== "-" ? m[1] : "";
}

/* The factor that shows the largest magnitude of `values` (SI) between 1 and 1000, else 1 (SI). */
function readableFactor(si, values) {
  const scales = UNIT_SCALES[si];
  const a = Math.max(0, ...values.filter((v) => typeof v === "number" && isFinite(v)).map(Math.abs));
  if (!scales || a === 0) return 1;
  const fits = scales.filter(([, f]) => a / f >= 1 - 1e-9);
  return fits.length ? fits[fits.length - 1][1] : scales[0][1];
}

function unitName(si, factor) {
  return (UNIT_SCALES[si] || []).find(([, f]) => f === factor)?.[0] || si;
}

/* Numbers typed in the displayed unit -> SI, and back. */
function toSI(x, input) { return tidy(x * Number(input.dataset.factor || 1)); }
function fromSI(x, input) { return tidy(x / Number(input.dataset.factor || 1)); }

/* (Re)label `input` with SI unit `si` and display factor `factor`, rebuilding its unit control
   (input.unitHost, when it has one): a <select> when the SI unit scales, else the unit as text.
   Changing the selector re-expresses the value typed so far, so the physical quantity stays the same. */
function setUnit(input, si, factor = 1) {
  input.dataset.si = si;
  input.dataset.factor = String(factor);
  const host = input.unitHost;
  if (!host) return;
  const scales = UNIT_SCALES[si];
  if (!scales) { host.replaceChildren(si ? h("span", { class: "unit" }, si) : ""); return; }
  const sel = h("select", { class: "unit-select", "aria-label": "unit of " + input.name, "data-unit-for": input.dataset.path || input.id },
    scales.map(([name, f]) => h("option", { value: String(f), selected: f === factor }, name)));
  sel.addEventListener("change", () => {
    const old = Number(input.dataset.factor), next = Number(sel.value);
    input.dataset.factor = sel.value;
    input.value = input.value.replace(/[^\s,;]+/g, (tok) => (isFinite(Number(tok)) ? String(tidy((Number(tok) * old) / next)) : tok));
    input.dispatchEvent(new Event("input", { bubbles: true }));
  });
  host.replaceChildren(sel);
}

/* Give each zero or blank measured input the unit most inputs of its SI unit show (so a lower corner
   "0, 0" reads in mm beside an upper corner of "200, 100" mm, not in m). */
function harmoniseUnits(root) {
  const inputs = [...root.querySelectorAll("input[data-si][data-factor]")].filter((i) => UNIT_SCALES[i.dataset.si]);
  const isZero = (i) => i.value.split(/[\s,;]+/).filter(Boolean).every((x) => Number(x) === 0);
  for (const si of new Set(inputs.map((i) => i.dataset.si))) {
    const counts = {};
    for (const i of inputs) if (i.dataset.si === si && !isZero(i)) counts[i.dataset.factor] = (counts[i.dataset.factor] || 0) + 1;
    const common = Object.entries(counts).sort((a, b) => b[1] - a[1])[0]?.[0];
    if (common) for (const i of inputs) if (i.dataset.si === si && isZero(i)) setUnit(i, si, Number(common));
  }
}
