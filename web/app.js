/* jetsph web page: a form generated from /v1/scenarios and /v1/presets, the job list with live progress
   (server-sent events read through fetch, so the API key header goes along), a job view with metrics,
   images, plots and downloads, and sweeps. Plain JavaScript, no build step. */
"use strict";

const TERMINAL = new Set(["succeeded", "failed", "cancelled"]);
const state = { scenarios: null, presets: null, examples: null, streams: new Map(), listTimer: null, view: null };
const $ = (sel, root = document) => root.querySelector(sel);

/* ---------- API ---------- */
function apiKey() { return localStorage.getItem("jetsph.apiKey") || ""; }

async function api(path, opts = {}) {
  const headers = Object.assign({}, opts.headers || {});
  if (apiKey()) headers["X-API-Key"] = apiKey();
  if (opts.json !== undefined) { headers["Content-Type"] = "application/json"; opts.body = JSON.stringify(opts.json); }
  const resp = await fetch(path, Object.assign({}, opts, { headers }));
  if (resp.status === 401) showBanner("The service needs an API key: open “API key” at the top and save it.");
  return resp;
}

async function apiJSON(path, opts) {
  const resp = await api(path, opts);
  const body = resp.headers.get("content-type")?.includes("json") ? await resp.json() : await resp.text();
  if (!resp.ok) throw Object.assign(new Error(problemText(body, resp.status)), { status: resp.status, body });
  return body;
}

function problemText(body, status) {
  if (body && typeof body === "object") return `${body.title || status}${body.detail ? ": " + body.detail : ""}`;
  return `HTTP ${status}`;
}

/* Server-sent events over fetch (EventSource cannot send the X-API-Key header). */
function streamEvents(path, onEvent, onEnd) {
  const ctl = new AbortController();
  (async () => {
    try {
      const resp = await api(path, { signal: ctl.signal, headers: { Accept: "text/event-stream" } });
      if (!resp.ok || !resp.body) throw new Error("HTTP " + resp.status);
      const reader = resp.body.pipeThrough(new TextDecoderStream()).getReader();
      let buf = "";
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        buf += value.replace(/\r\n/g, "\n");
        let i;
        while ((i = buf.indexOf("\n\n")) >= 0) {
          const block = buf.slice(0, i); buf = buf.slice(i + 2);
          let event = "message", data = "";
          for (const line of block.split("\n")) {
            if (line.startsWith("event:")) event = line.slice(6).trim();
            else if (line.startsWith("data:")) data += line.slice(5).trim();
          }
          if (data) { try { onEvent(event, JSON.parse(data)); } catch (e) { /* ignore a bad frame */ } }
        }
      }
    } catch (e) { if (e.name === "AbortError") return; }
    onEnd && onEnd();
  })();
  return ctl;
}

/* ---------- helpers ---------- */
function h(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else e.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined && c !== false) e.append(c instanceof Node ? c : String(c));
  return e;
}

function showBanner(text, kind = "error") {
  const b = $("#banner");
  b.textContent = text; b.className = kind; b.hidden = !text;
}

/* A label from a field name: sentence case, acronyms kept (numerics.cfl -> "CFL", min_dt -> "Min dt"). */
const ACRONYMS = { cfl: "CFL", xsph: "XSPH", sph: "SPH", dt: "dt", "2d": "2D", "3d": "3D" };
function fieldLabel(name) {
  const words = name.split("_").map((w) => ACRONYMS[w] || w);
  return words.join(" ").replace(/^[a-z]/, (c) => c.toUpperCase());
}

/* A schema description as help for the form: first line, no Python or CLI wording (None, True/False,
   backticks, "(jetsph presets)"). */
function plainHelp(text) {
  return (text || "").split("\n")[0].replace(/`([^`]+)`/g, "$1").replace(/\s*\(jetsph [^)]*\)/g, "")
    .replace(/\bmust be null\b/g, "must be blank").replace(/\bNone\b/g, "blank")
    .replace(/\bTrue:/g, "On:").replace(/\bFalse:/g, "off:");
}

function fmtNum(v) {
  if (typeof v !== "number") return String(v);
  if (v === 0 || !isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (Number.isInteger(v) && a < 1e7) return String(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(3);
  return String(Number(v.toPrecision(4)));
}

function stateBadge(s) {
  const icon = { queued: "…", compiling: "⚙", running: "▶", succeeded: "✔", failed: "✖", cancelled: "■", cancelling: "■" }[s] || "•";
  return h("span", { class: "badge state-" + s, "data-state": s }, `${icon} ${s}`);
}

function progressBar(fraction, label) {
  const pct = Math.round((fraction || 0) * 100);
  return h("span", { class: "progress" },
    h("progress", { max: 100, value: pct, "aria-label": label || "progress" }),
    h("span", { class: "pct" }, `${pct} %`));
}

function download(path, name) {
  return h("a", { href: path, download: name, class: "button", onclick: async (ev) => {
    if (!apiKey()) return;                      // plain link; with a key fetch it with the header
    ev.preventDefault();
    const resp = await api(path);
    if (!resp.ok) { showBanner(`Download failed: HTTP ${resp.status}`); return; }
    const url = URL.createObjectURL(await resp.blob());
    const a = h("a", { href: url, download: name }); document.body.append(a); a.click(); a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  } }, name);
}

/* ---------- JSON Schema → form ---------- */
function resolveRef(schema, root) {
  if (schema && schema.$ref) return root.$defs[schema.$ref.split("/").pop()];
  return schema;
}

/* Normalise a property schema: {kind, nullable, schema}. */
function classify(prop, root) {
  let s = resolveRef(prop, root), nullable = false;
  if (prop.anyOf) {
    const opts = prop.anyOf.filter((o) => o.type !== "null");
    nullable = opts.length < prop.anyOf.length;
    s = opts.length === 1 ? Object.assign({}, resolveRef(opts[0], root)) : { type: "json" };
  }
  s = Object.assign({}, s, { description: prop.description || s.description, default: prop.default, title: prop.title || s.title });
  let kind = "json";
  if (s.const !== undefined) kind = "const";
  else if (s.enum) kind = "enum";
  else if (s.type === "number" || s.type === "integer") kind = "number";
  else if (s.type === "boolean") kind = "boolean";
  else if (s.type === "string") kind = "string";
  else if (s.type === "object" && s.properties) kind = "object";
  else if (s.type === "array" && s.items && ["number", "integer"].includes(s.items.type)) kind = "vector";
  else if (s.type === "array" && s.items && (s.items.$ref || s.items.oneOf)) kind = "list";
  return { kind, nullable, s };
}

function buildFields(schema, root, prefix, container, required) {
  for (const [name, prop] of Object.entries(schema.properties || {})) {
    const path = prefix ? `${prefix}.${name}` : name;
    const c = classify(prop, root);
    if (c.kind === "const") continue;
    const target = !prefix && prop["x-advanced"] ? container.advanced : container.main;  // the spec marks advanced fields
    if (c.kind === "list") { target.append(listEditor(name, path, c, root)); continue; }
    if (c.kind === "object") {
      const fs = h("fieldset", { class: "group", "data-path": path, "data-nullable": c.nullable ? "1" : null });
      fs.append(h("legend", {}, fieldLabel(name)));
      const [about, offText] = (c.s.description || "").split("\n")[0].split(/;\s*None:\s*/);
      if (about) fs.append(h("p", { class: "help" }, plainHelp(about)));
      const inner = { main: h("div", { class: "fields" }), advanced: null };
      inner.advanced = inner.main;
      if (c.nullable) {
        const id = "f-" + path.replace(/\W/g, "_") + "-on";
        const cb = h("input", { type: "checkbox", id, class: "group-toggle", "data-toggle": path,
          onchange: () => { inner.main.hidden = !cb.checked; if (cb.checked) fillFromPreset(fs); } });
        fs.append(h("label", { for: id, class: "inline" }, cb, ` set explicitly (unticked: ${(offText || "the default").replace(/\.$/, "")})`));
        inner.main.hidden = true;
      }
      fs.append(inner.main);
      buildFields(c.s, root, path, inner, c.s.required || []);
      linkUnitsToEnum(inner.main);
      target.append(fs);
      continue;
    }
    target.append(fieldRow(name, path, c, required.includes(name)));
  }
}

function fieldRow(name, path, c, isRequired) {
  const s = c.s, id = "f-" + path.replace(/\W/g, "_"), unit = unitOf(s.description);
  const attrs = { id, name: path, "data-path": path, "data-kind": c.kind, "data-nullable": c.nullable ? "1" : null,
    "aria-describedby": id + "-help " + id + "-err" };
  let input;
  if (name === "rock" && state.presets) {
    input = h("select", Object.assign({ "data-preset": "1" }, attrs), state.presets.filter((p) => ["elastic", "hjc"].includes(p.model)).map((p) =>
      h("option", { value: p.name }, p.name)));
  } else if (c.kind === "enum") {
    input = h("select", attrs, c.nullable ? h("option", { value: "" }, "(none)") : null,
      s.enum.map((v) => h("option", { value: String(v) }, String(v))));
    input.dataset.enumValues = JSON.stringify(s.enum);  // options may mix numbers and strings (dimension)
  } else if (c.kind === "boolean") {
    input = h("input", Object.assign({ type: "checkbox" }, attrs));
  } else if (c.kind === "number") {
    input = h("input", Object.assign({ type: "text", inputmode: "decimal", autocomplete: "off", spellcheck: "false",
      placeholder: c.nullable ? "blank: automatic" : (isRequired ? "required" : "") }, attrs));
    for (const k of ["minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"]) if (s[k] !== undefined) input.dataset[k] = s[k];
    if (s.type === "integer") input.dataset.integer = "1";
  } else if (c.kind === "string") {
    input = h("input", Object.assign({ type: "text", maxlength: s.maxLength, pattern: s.pattern }, attrs));
  } else if (c.kind === "vector") {
    input = h("input", Object.assign({ type: "text", placeholder: "comma separated, e.g. 0, 0" }, attrs));
  } else {
    input = h("textarea", Object.assign({ rows: 4, spellcheck: "false", placeholder: c.nullable ? "blank: automatic" : (isRequired ? "JSON (required)" : "JSON; blank: the default") }, attrs));
  }
  if (isRequired) input.dataset.required = "1";
  const measured = c.kind === "number" || c.kind === "vector";
  if (measured) { input.unitHost = h("span", { class: "unit-control" }); setUnit(input, unit); }
  setValue(input, s.default);
  const bounds = [["minimum", "≥"], ["exclusiveMinimum", ">"], ["maximum", "≤"], ["exclusiveMaximum", "<"]].filter(([k]) => s[k] !== undefined);
  const limits = bounds.map(([k, op]) => `${op} ${s[k]}`);
  const limitUnit = unit && bounds.some(([k]) => s[k] !== 0) ? " " + unit : "";
  const label = h("label", { for: id }, fieldLabel(name), isRequired ? h("abbr", { title: "required", class: "req" }, " *") : null);
  const about = measured && unit ? plainHelp(s.description).replace(` [${unit}]`, "") : plainHelp(s.description);  // the unit sits beside the input
  const help = h("div", { class: "help", id: id + "-help" }, about,
    limits.length ? h("span", { class: "limits" }, ` Allowed: ${limits.join(", ")}${limitUnit}.`) : null);
  const err = h("div", { class: "field-error", id: id + "-err", role: "alert", "aria-live": "polite" });
  const control = c.kind === "boolean" ? h("div", {}, input, " ", h("span", { class: "help" }, "on / off"))
    : measured ? h("div", { class: "input-row" }, input, input.unitHost) : input;
  const row = h("div", { class: "field kind-" + c.kind, "data-field": path }, label, control, help, err);
  if (input.dataset.preset) row.append(presetInfo(input));
  if (path === "materials" && state.presets) row.append(presetPicker(input));
  return row;
}

/* The parameters and sources of the preset chosen in `select`, kept in step with it. */
function presetInfo(select) {
  const info = h("div", { class: "preset-info" });
  const show = () => {
    const p = state.presets.find((q) => q.name === select.value);
    info.replaceChildren(p ? h("details", {}, h("summary", {}, "Preset parameters and sources"),
      h("p", { class: "help" }, p.description),
      h("table", { class: "kv" }, h("tbody", {}, Object.entries(p.parameters).map(([k, v]) =>
        h("tr", {}, h("th", {}, k), h("td", {}, typeof v === "object" && v ? JSON.stringify(v) : fmtNum(v)),
          h("td", { class: "help" }, p.sources[k] || "")))))) : "");
  };
  select.addEventListener("change", show); show();
  return info;
}

/* Ticking a nullable group whose off state is "the preset's" (failure) fills it with the values of the
   preset chosen on the form, so the user edits the preset's criterion instead of starting from none/0. */
function fillFromPreset(fieldset) {
  const form = fieldset.closest("form"), select = form?.querySelector("[data-preset]");
  const preset = select && state.presets?.find((p) => p.name === select.value);
  const values = preset?.parameters?.[fieldset.dataset.path.split(".").pop()];
  if (!values || typeof values !== "object") return;
  for (const [k, v] of Object.entries(values)) {
    const input = fieldset.querySelector(`[data-path="${fieldset.dataset.path}.${k}"][data-kind]`);
    if (input) { setValue(input, v); input.dispatchEvent(new Event("change", { bubbles: true })); }
  }
}

/* An enum whose description gives a unit per option ("'travel_distance': ... [m]; ...") sets the unit of the
   sibling numbers described as "... by <enum name>" (failure.threshold follows failure.criterion); a number
   whose unit changes is cleared, since it now means another quantity. */
function linkUnitsToEnum(container) {
  for (const sel of container.querySelectorAll(":scope > .field > select[data-kind='enum']")) {
    const name = sel.dataset.path.split(".").pop(), desc = sel.closest(".field").querySelector(".help").textContent;
    const units = Object.fromEntries([...desc.matchAll(/'(\w+)':[^;]*?\[([^\]]+)\]/g)].map((m) => [m[1], m[2] === "-" ? "" : m[2]]));
    if (!Object.keys(units).length) continue;
    const followers = [...container.querySelectorAll(":scope > .field > .input-row > input[data-kind='number']")]
      .filter((i) => i.closest(".field").querySelector(".help").textContent.includes("by " + name));
    const apply = () => followers.forEach((i) => {
      const si = units[sel.value] ?? "";
      if (si !== i.dataset.si) { setUnit(i, si); setValue(i, null); }
    });
    sel.addEventListener("change", apply); apply();
  }
}

function setValue(input, v) {
  const kind = input.dataset.kind;
  if (kind === "boolean") input.checked = !!v;
  else if (kind === "number" || kind === "vector") {
    const values = Array.isArray(v) ? v : (typeof v === "number" ? [v] : []);
    setUnit(input, input.dataset.si || "", readableFactor(input.dataset.si, values));
    input.value = kind === "vector" ? values.map((x) => fromSI(x, input)).join(", ") : (typeof v === "number" ? String(fromSI(v, input)) : "");
  }
  else if (kind === "json") input.value = v === undefined || v === null ? "" : JSON.stringify(v, null, 1);
  else input.value = v === undefined || v === null ? "" : String(v);
}

/* The problem with a number input's value (in its displayed unit) against its SI limits, or null. */
function checkNumber(input) {
  const raw = input.value.trim(), d = input.dataset;
  if (raw === "") return d.required ? "required" : null;
  if (!isFinite(Number(raw))) return "not a number";
  const v = toSI(Number(raw), input), unit = d.si ? " " + d.si : "";
  const shown = (limit) => `${limit}${Number(limit) !== 0 ? unit : ""}`;
  if (d.integer && !Number.isInteger(v)) return "must be a whole number";
  if (d.minimum !== undefined && v < Number(d.minimum)) return `must be ≥ ${shown(d.minimum)}`;
  if (d.exclusiveMinimum !== undefined && v <= Number(d.exclusiveMinimum)) return `must be > ${shown(d.exclusiveMinimum)}`;
  if (d.maximum !== undefined && v > Number(d.maximum)) return `must be ≤ ${shown(d.maximum)}`;
  if (d.exclusiveMaximum !== undefined && v >= Number(d.exclusiveMaximum)) return `must be < ${shown(d.exclusiveMaximum)}`;
  return null;
}

/* Read the form into a spec; returns {spec, errors: {path: message}}. */
function readForm(form) {
  const spec = { scenario: form.dataset.scenario }, errors = {};
  for (const fs of form.querySelectorAll("fieldset[data-list]")) setPath(spec, fs.dataset.list, []);
  const skip = [...form.querySelectorAll("fieldset[data-nullable='1']")]
    .filter((fs) => !fs.querySelector(":scope > label .group-toggle").checked).map((fs) => fs.dataset.path);
  for (const p of skip) setPath(spec, p, null);
  for (const input of form.querySelectorAll("[data-path][data-kind]")) {
    const path = input.dataset.path, kind = input.dataset.kind, nullable = input.dataset.nullable === "1";
    if (skip.some((p) => path.startsWith(p + "."))) continue;
    const raw = typeof input.value === "string" ? input.value.trim() : "";
    let value;
    if (kind === "boolean") value = input.checked;
    else if (kind === "number") {
      const msg = checkNumber(input);
      if (msg) { errors[path] = msg; continue; }
      if (raw === "") { if (nullable) value = null; else continue; } else value = toSI(Number(raw), input);
    } else if (kind === "enum") {
      if (raw === "") { if (nullable) value = null; else continue; }
      else value = JSON.parse(input.dataset.enumValues).find((v) => String(v) === raw) ?? raw;
    } else if (kind === "vector") {
      if (raw === "") { if (input.dataset.required) errors[path] = "required"; continue; }
      value = raw.split(/[\s,;]+/).filter(Boolean).map((x) => toSI(Number(x), input));
      if (value.some((x) => !isFinite(x))) { errors[path] = "numbers separated by commas"; continue; }
    } else if (kind === "json") {
      if (raw === "") { if (input.dataset.required) errors[path] = "required"; else if (nullable) setPath(spec, path, null); continue; }
      try { value = JSON.parse(raw); } catch (e) { errors[path] = "not valid JSON: " + e.message; continue; }
    } else {
      if (raw === "" && input.dataset.required) { errors[path] = "required"; continue; }
      if (input.pattern && raw && !new RegExp("^(?:" + input.pattern + ")$").test(raw)) { errors[path] = "does not match " + input.pattern; continue; }
      value = raw;
    }
    setPath(spec, path, value);
  }
  return { spec, errors };
}

function setPath(obj, path, value) {
  const parts = path.split(".");
  let o = obj;
  parts.slice(0, -1).forEach((p, i) => {
    if (typeof o[p] !== "object" || o[p] === null) o[p] = /^\d+$/.test(parts[i + 1]) ? [] : {};
    o = o[p];
  });
  o[parts[parts.length - 1]] = value;
}

function fillForm(form, spec, prefix = "") {
  for (const [k, v] of Object.entries(spec)) {
    const path = prefix ? `${prefix}.${k}` : k;
    const fs = form.querySelector(`fieldset[data-path="${path}"]`);
    if (fs?.setItems) { fs.setItems(v); continue; }
    if (fs) {
      const toggle = fs.querySelector(":scope > label .group-toggle");
      if (toggle) { toggle.checked = v !== null; toggle.dispatchEvent(new Event("change")); }
      if (v && typeof v === "object") fillForm(form, v, path);
      continue;
    }
    const input = form.querySelector(`[data-path="${path}"][data-kind]`);
    if (input) { setValue(input, v); input.dispatchEvent(new Event("change")); }
  }
}

function clearErrors(form) {
  form.querySelectorAll(".field-error").forEach((e) => { e.textContent = ""; });
  form.querySelectorAll(".invalid").forEach((e) => e.classList.remove("invalid"));
  form.querySelectorAll("[aria-invalid]").forEach((e) => e.removeAttribute("aria-invalid"));
  const s = $(".form-errors", form); s.hidden = true; s.replaceChildren();
}

/* Show {field path: message}; a path not on the form goes to its nearest shown ancestor or the summary. */
function showErrors(form, errors, source) {
  const summary = $(".form-errors", form), items = [];
  for (const [path, msg] of errors) {
    let p = path, row = null;
    while (p && !(row = form.querySelector(`.field[data-field="${p}"], fieldset[data-path="${p}"]`))) p = p.split(".").slice(0, -1).join(".");
    const text = `${msg}`;
    if (row) {
      row.classList.add("invalid");
      const err = row.matches(".field") ? $(".field-error", row) : (row.querySelector(":scope > .field-error") ||
        row.insertBefore(h("div", { class: "field-error", role: "alert" }), row.children[1] || null));
      err.textContent = (err.textContent ? err.textContent + " · " : "") + "⚠ " + text;
      const input = row.querySelector("[data-kind]"); if (input) input.setAttribute("aria-invalid", "true");
    }
    items.push(h("li", {}, h("a", { href: "#", onclick: (ev) => { ev.preventDefault(); row?.querySelector("input,select,textarea")?.focus(); } },
      h("code", {}, path)), ": ", text));
  }
  if (items.length) {
    summary.replaceChildren(h("p", {}, source === "server" ? "The service rejected the spec:" : "Please fix these fields before submitting:"), h("ul", {}, items));
    summary.hidden = false;
    const first = form.querySelector(".invalid [data-kind]"); first?.focus();
  }
}

/* 422 errors → [path, reason]; model-level ones ("(root)", "Value error, standoff: ...") name fields in the reason. */
function mapServerErrors(errors) {
  const out = [];
  for (const e of errors || []) {
    let field = e.field, reason = e.reason.replace(/^Value error,\s*/, "");
    const m = reason.match(/^([a-z_][a-z0-9_.]*(?:,\s*[a-z_][a-z0-9_.]*)*):\s+(.*)$/i);
    const names = m ? m[1].split(/,\s*/) : [];
    if (m && names.every((n) => /^[a-z_][a-z0-9_.]*$/.test(n))) {
      const base = field === "(root)" || field === "(body)" ? "" : field + ".";
      for (const n of names) out.push([base + n, m[2]]);
      continue;
    }
    out.push([field, reason]);
  }
  return out;
}

/* ---------- views ---------- */
async function loadCatalogue() {
  if (state.scenarios) return;
  const [scenarios, presets, examples] = await Promise.all([apiJSON("/v1/scenarios"), apiJSON("/v1/presets"), apiJSON("/v1/examples")]);
  Object.assign(state, { scenarios, presets, examples });
}

async function homeView(main) {
  await loadCatalogue();
  const formBox = h("section", { class: "card", id: "new-job" }, h("h2", {}, "New job"));
  const jobsBox = h("section", { class: "card", id: "jobs" }, h("h2", {}, "Jobs"),
    h("div", { class: "row" }, h("label", { for: "job-filter" }, "Show "),
      h("select", { id: "job-filter", onchange: () => refreshJobs() }, ["all", "queued", "running", "succeeded", "failed", "cancelled"].map((s) => h("option", { value: s }, s))),
      h("button", { type: "button", onclick: () => refreshJobs() }, "Refresh")),
    h("div", { id: "job-list" }, "Loading…"),
    h("div", { class: "actions" }, h("button", { type: "button", id: "compare-selected", disabled: true, onclick: () => {
      location.hash = "#/compare/" + [...document.querySelectorAll("input.compare-pick:checked")].map((c) => c.value).join(",");
    } }, "Compare selected jobs"), h("span", { class: "help" }, "Tick two or more finished jobs to see their metrics and images side by side.")));
  jobsBox.addEventListener("change", (ev) => {
    if (ev.target.matches("input.compare-pick")) $("#compare-selected").disabled = document.querySelectorAll("input.compare-pick:checked").length < 2;
  });
  main.replaceChildren(h("nav", { class: "jump", "aria-label": "On this page" }, h("a", { href: "#jobs", onclick: jumpTo("jobs") }, "↓ Jobs"),
    h("a", { href: "#new-job", onclick: jumpTo("new-job") }, "↓ New job")), h("div", { class: "layout" }, formBox, jobsBox));
  buildJobForm(formBox, { onSubmitted: () => refreshJobs() });
  await refreshJobs();
}

function buildJobForm(box, { onSubmitted, submitLabel = "Submit job", onSpec } = {}) {
  const scenarioSel = h("select", { id: "scenario" }, Object.keys(state.scenarios).map((k) => h("option", { value: k }, k)));
  const exampleSel = h("select", { id: "example" }, h("option", { value: "" }, "(none — start from defaults)"),
    state.examples.map((k) => h("option", { value: k }, k)));
  const formHost = h("div");
  box.append(h("div", { class: "picker" },
    h("div", { class: "field" }, h("label", { for: "scenario" }, "Scenario"), scenarioSel,
      h("div", { class: "help", id: "scenario-help" })),
    h("div", { class: "field" }, h("label", { for: "example" }, "Start from a shipped example"), exampleSel,
      h("div", { class: "help" }, "tiny_tank_2d runs in seconds; waterjet_2d takes minutes."))), formHost);
  let form;
  const render = (scenario, values) => {
    const schema = state.scenarios[scenario];
    $("#scenario-help", box).textContent = (schema.description || "").split("\n")[0];
    form = h("form", { class: "spec-form", novalidate: true, "data-scenario": scenario });
    const main = h("div", { class: "fields" }), advanced = h("div", { class: "fields" });
    buildFields(schema, schema, "", { main, advanced }, schema.required || []);
    const status = h("div", { class: "submit-status", role: "status", "aria-live": "polite" });
    const button = h("button", { type: "submit", class: "primary", id: "submit-job" }, submitLabel);
    const estimate = h("div", { class: "estimate help", id: "estimate", hidden: true });
    const sketch = schema.properties?.bodies ? h("figure", { class: "sketch-box", id: "geometry-sketch" }) : null;
    form.append(h("div", { class: "form-errors", role: "alert", hidden: true }), ...(sketch ? [sketch] : []), main,
      h("details", { class: "advanced" }, h("summary", {}, "Advanced settings"), advanced),
      estimate, h("div", { class: "actions" }, button, status));
    if (values) fillForm(form, values);
    harmoniseUnits(form);
    const redraw = () => {
      const { spec } = readForm(form);
      if (sketch) {
        sketch.replaceChildren(geometrySketch(spec), h("figcaption", { class: "help" }, "Preview of the bodies and walls (x across, z up)."));
        offerMaterials(form, spec);
      }
      showEstimate(estimate, spec);
    };
    form.addEventListener("input", redraw);
    form.addEventListener("change", redraw);
    redraw();
    form.addEventListener("input", (ev) => {
      const row = ev.target.closest(".field"); if (!row) return;
      row.classList.remove("invalid"); $(".field-error", row).textContent = "";
      if (ev.target.dataset.kind === "number") { const msg = checkNumber(ev.target); if (msg) { $(".field-error", row).textContent = "⚠ " + msg; row.classList.add("invalid"); } }
    });
    /* One submission at a time: the button stays disabled while it is in flight and for a moment after a
       success, so a double click (or Enter pressed twice) queues one job. */
    form.addEventListener("submit", async (ev) => {
      ev.preventDefault();
      if (button.disabled) return;
      clearErrors(form);
      const { spec, errors } = readForm(form);
      if (Object.keys(errors).length) { showErrors(form, Object.entries(errors), "client"); status.textContent = "Not submitted."; return; }
      button.disabled = true;
      let cooldown = 0;
      try {
        if (onSpec) { await onSpec(spec, form); return; }
        status.textContent = "Submitting…";
        const resp = await api("/v1/jobs", { method: "POST", json: spec });
        const body = await resp.json().catch(() => ({}));
        if (resp.status === 422) { showErrors(form, mapServerErrors(body.errors), "server"); status.textContent = "Rejected (422)."; return; }
        if (!resp.ok) { status.textContent = problemText(body, resp.status); return; }
        status.replaceChildren("Submitted ", h("a", { href: `#/jobs/${body.id}` }, body.id), ".");
        cooldown = 1500;
        onSubmitted && onSubmitted(body);
      } finally {
        setTimeout(() => { button.disabled = false; }, cooldown);
      }
    });
    formHost.replaceChildren(form);
  };
  scenarioSel.value = state.scenarios.waterjet ? "waterjet" : Object.keys(state.scenarios)[0];
  scenarioSel.addEventListener("change", () => { exampleSel.value = ""; render(scenarioSel.value); });
  exampleSel.addEventListener("change", async () => {
    if (!exampleSel.value) { render(scenarioSel.value); return; }
    const spec = await apiJSON(`/v1/examples/${encodeURIComponent(exampleSel.value)}`);
    scenarioSel.value = spec.scenario;
    render(spec.scenario, spec);
  });
  render(scenarioSel.value);
  return { getForm: () => form };
}

/* The service's run-time and memory estimate of `spec`, when it offers one (POST /v1/estimate, assumed to
   answer a flat object of numbers such as particles, wall_time_s, memory_bytes): each numeric field is
   shown with the unit its name ends in. Debounced; hidden when the route is missing or the spec invalid. */
function showEstimate(box, spec) {
  clearTimeout(state.estimateTimer);
  if (state.noEstimate) return;
  state.estimateTimer = setTimeout(async () => {
    const resp = await api("/v1/estimate", { method: "POST", json: spec }).catch(() => null);
    if (resp && [404, 405].includes(resp.status)) { state.noEstimate = true; box.hidden = true; return; }
    const body = resp?.ok ? await resp.json().catch(() => null) : null;
    const shown = Object.entries(body || {}).filter(([, v]) => typeof v === "number");
    box.hidden = !shown.length;
    box.replaceChildren("Estimate before submitting: ", shown.map(([k, v]) => `${prettyKey(k)} ${fmtNum(v)}${metricUnit(k) ? " " + metricUnit(k) : ""}`).join(" · "));
  }, 600);
}

async function refreshJobs() {
  const list = $("#job-list");
  if (!list) return;
  const filter = $("#job-filter")?.value || "all";
  let page;
  try { page = await apiJSON("/v1/jobs?limit=50" + (filter !== "all" ? `&status=${filter}` : "")); }
  catch (e) { list.textContent = e.message; return; }
  if (!page.items.length) { list.replaceChildren(h("p", { class: "help" }, "No jobs yet. Fill in the form and submit one.")); return; }
  const table = h("table", { class: "jobs" }, h("thead", {}, h("tr", {}, ["", "Job", "State", "Progress", "Simulated", ""].map((t) => h("th", { scope: "col" }, t)))),
    h("tbody", {}, page.items.map(jobRow)));
  list.replaceChildren(table);
  for (const j of page.items) if (!TERMINAL.has(j.state)) watchJob(j.id);
  clearTimeout(state.listTimer);
  if (page.items.some((j) => !TERMINAL.has(j.state))) state.listTimer = setTimeout(refreshJobs, 5000);
}

/* A click handler scrolling to the element `id` (the hash belongs to the router). */
function jumpTo(id) { return (ev) => { ev.preventDefault(); document.getElementById(id)?.scrollIntoView(); }; }

function jobRow(j) {
  const tr = h("tr", { "data-job": j.id, "data-state": j.state });
  fillJobRow(tr, j);
  return tr;
}

function fillJobRow(tr, j) {
  tr.dataset.state = j.state;
  const picked = tr.querySelector("input.compare-pick")?.checked;
  const actions = h("td", { class: "actions" });
  if (!TERMINAL.has(j.state)) actions.append(h("button", { type: "button", class: "cancel", onclick: () => cancelJob(j.id) }, "Cancel"));
  else actions.append(h("button", { type: "button", class: "delete", onclick: async () => {
    if (!confirm(`Delete job ${j.id} and its files?`)) return;
    await api(`/v1/jobs/${j.id}`, { method: "DELETE" }); refreshJobs();
  } }, "Delete"));
  tr.replaceChildren(
    h("td", { "data-label": "Compare", class: "pick" }, h("input", { type: "checkbox", class: "compare-pick", value: j.id,
      checked: picked, "aria-label": `compare ${j.title || j.id}` })),
    h("td", { "data-label": "Job" }, h("a", { href: `#/jobs/${j.id}`, class: "job-link" }, j.title || j.id), h("div", { class: "help" }, `${j.scenario} · ${j.id}`)),
    h("td", { "data-label": "State" }, stateBadge(j.state), progressMessage(j), j.error ? h("div", { class: "help err" }, j.error) : null),
    h("td", { "data-label": "Progress" }, progressBar(j.progress.fraction, `progress of ${j.title || j.id}`)),
    h("td", { "data-label": "Simulated" }, `${fmtNum(j.progress.time)} s, ${j.progress.step} steps`),
    actions);
}

/* The job's progress message (e.g. while compiling), when the service sends one in progress.message. */
function progressMessage(j) {
  const msg = j.progress?.message;
  return typeof msg === "string" && msg ? h("div", { class: "help progress-message" }, msg) : null;
}

function watchJob(id, onUpdate) {
  const key = id + (onUpdate ? ":view" : "");
  if (state.streams.has(key)) return;
  if (!onUpdate && [...state.streams.keys()].filter((k) => !k.endsWith(":view")).length >= 4) return; // browsers allow ~6 connections
  const ctl = streamEvents(`/v1/jobs/${id}/events`, (event, job) => {
    document.querySelectorAll(`tr[data-job="${id}"]`).forEach((tr) => fillJobRow(tr, job));
    onUpdate && onUpdate(job, event);
  }, () => { state.streams.delete(key); });
  state.streams.set(key, ctl);
}

function stopStreams() { for (const c of state.streams.values()) c.abort(); state.streams.clear(); clearTimeout(state.listTimer); }

async function cancelJob(id) {
  const resp = await api(`/v1/jobs/${id}/cancel`, { method: "POST" });
  if (!resp.ok) { const b = await resp.json().catch(() => ({})); showBanner("Cancel: " + problemText(b, resp.status)); }
  else showBanner("");
  const j = await apiJSON(`/v1/jobs/${id}`).catch(() => null);
  if (j) document.querySelectorAll(`tr[data-job="${id}"]`).forEach((tr) => fillJobRow(tr, j));
  if (state.view === "job") jobView($("#main"), id);
}

/* ---------- job view ---------- */
const SUFFIX_UNITS = [["_m2_s2", "m²/s²"], ["_m_s", "m/s"], ["_per_s", "1/s"], ["_pa", "Pa"], ["_mb", "MB"], ["_bytes", "B"], ["_percent", "%"],
  ["_kg", "kg"], ["_j", "J"], ["_n", "N"], ["_m", "m"], ["_s", "s"]];

function metricUnit(key, siblings) {
  if (siblings && typeof siblings[key + "_unit"] === "string") return siblings[key + "_unit"];
  for (const [suf, u] of SUFFIX_UNITS) if (key.endsWith(suf)) return u;
  return "";
}

function prettyKey(key) {
  let k = key;
  for (const [suf] of SUFFIX_UNITS) if (k.endsWith(suf)) { k = k.slice(0, -suf.length); break; }
  return k.replace(/_/g, " ");
}

function metricsTable(metrics) {
  const SECTION_TITLES = { scenario: "Scenario results", run: "Run", resolved: "Resolved inputs" };
  const wrap = h("div", { class: "metrics" });
  const order = ["scenario", "run", "resolved", ...Object.keys(metrics).filter((k) => !["scenario", "run", "resolved"].includes(k))];
  for (const sec of order) {
    const data = metrics[sec];
    if (!data || typeof data !== "object") continue;
    const rows = [];
    const walk = (obj, prefix) => {
      for (const [k, v] of Object.entries(obj)) {
        if (k.endsWith("_unit")) continue;
        if (v && typeof v === "object" && !Array.isArray(v)) { walk(v, prefix + k + " · "); continue; }
        const unit = metricUnit(k, obj);
        const shown = Array.isArray(v) ? v.map(fmtNum).join(", ") : v === null ? "—" : fmtNum(v);
        rows.push(h("tr", { "data-metric": prefix + k }, h("th", { scope: "row" }, prefix + prettyKey(k)), h("td", { class: "num" }, shown), h("td", { class: "unit" }, unit)));
      }
    };
    walk(data, "");
    const table = h("table", { class: "kv metrics-table", "data-section": sec },
      h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "Metric"), h("th", { scope: "col" }, "Value"), h("th", { scope: "col" }, "Unit"))),
      h("tbody", {}, rows));
    const block = sec === "resolved" ? h("details", {}, h("summary", {}, SECTION_TITLES[sec]), table)
      : h("div", {}, h("h3", {}, SECTION_TITLES[sec] || sec), table);
    wrap.append(block);
  }
  return wrap;
}

function parseCSV(text) {
  const lines = text.trim().split(/\r?\n/);
  const cols = lines[0].split(",").map((c) => c.trim());
  const data = Object.fromEntries(cols.map((c) => [c, []]));
  for (const line of lines.slice(1)) line.split(",").forEach((v, i) => data[cols[i]]?.push(Number(v)));
  return { cols, data };
}

function seriesUnit(col) {
  if (col === "time" || col === "dt") return "s";
  if (/pressure/.test(col)) return "Pa";
  if (/velocity/.test(col)) return "m/s";
  if (/energy/.test(col)) return "J";
  if (/momentum/.test(col)) return "kg m/s";
  if (/mass/.test(col)) return "kg";
  return "";
}

function plotBox(ts, defaults, dim) {
  const cols = ts.cols.filter((c) => c !== "time");
  const box = h("div", { class: "plot-box" });
  const sel = h("select", { id: "ts-column", "aria-label": "quantity to plot" }, cols.map((c) => h("option", { value: c }, `${c.replace(/_/g, " ")}${seriesUnit(c) ? ` [${seriesUnit(c)}]` : ""}`)));
  const area = h("div", { class: "plot-area" });
  const draw = (col) => {
    area.replaceChildren();
    const unit = seriesUnit(col);
    JetPlot.linePlot(area, { title: col.replace(/_/g, " "), xLabel: "time", xUnit: "s", yLabel: col.replace(/_/g, " "), yUnit: unit,
      series: [{ name: col, x: ts.data.time, y: ts.data[col] }] });
  };
  sel.addEventListener("change", () => draw(sel.value));
  box.append(h("label", { for: "ts-column" }, "Plot another quantity: "), sel, area);
  sel.value = defaults.find((c) => cols.includes(c)) || cols[0];
  draw(sel.value);
  if (dim === 2) box.append(h("p", { class: "help" }, "2D run: masses, momenta and energies are per metre of thickness."));
  if (dim === "axisymmetric") box.append(h("p", { class: "help" }, "Axisymmetric run: masses, energies and the z momentum are the whole revolved body's (each particle a ring); momentum_x sums ring radial momenta, which cancel in the body."))
  return box;
}

async function jobView(main, id) {
  let job;
  try { job = await apiJSON(`/v1/jobs/${id}`); } catch (e) { main.replaceChildren(h("section", { class: "card" }, h("h2", {}, "Job " + id), h("p", {}, e.message), h("a", { href: "#/" }, "← Jobs"))); return; }
  const head = h("section", { class: "card", id: "job-head" });
  const results = h("section", { class: "card", id: "results" }, h("h2", {}, "Results"));
  main.replaceChildren(h("p", {}, h("a", { href: "#/" }, "← All jobs")), head, results);
  const renderHead = (j) => {
    head.replaceChildren(h("h2", {}, j.title || j.id),
      h("table", { class: "kv" }, h("tbody", {},
        h("tr", {}, h("th", {}, "Job"), h("td", {}, j.id)),
        h("tr", {}, h("th", {}, "Scenario"), h("td", {}, j.scenario)),
        h("tr", {}, h("th", {}, "State"), h("td", { id: "job-state" }, stateBadge(j.state), progressMessage(j), j.error ? h("div", { class: "err" }, j.error) : null)),
        h("tr", {}, h("th", {}, "Progress"), h("td", { id: "job-progress" }, progressBar(j.progress.fraction, "job progress"), ` ${fmtNum(j.progress.time)} s simulated, ${j.progress.step} steps, ${fmtNum(j.progress.wall_s)} s wall`)),
        h("tr", {}, h("th", {}, "Attempts"), h("td", {}, `${j.attempts} of ${j.max_attempts}`)),
        h("tr", {}, h("th", {}, "Submitted"), h("td", {}, new Date(j.timings.created_at).toLocaleString(), j.timings.run_s != null ? ` · ran ${fmtNum(j.timings.run_s)} s` : "")))),
      h("div", { class: "actions" },
        TERMINAL.has(j.state) ? null : h("button", { type: "button", class: "cancel", onclick: () => cancelJob(j.id) }, "Cancel job"),
        h("span", { class: "downloads" }, "Downloads: ",
          download(`/v1/jobs/${j.id}/files/result.h5`, "result.h5"), download(`/v1/jobs/${j.id}/files/metrics.json`, "metrics.json"),
          download(`/v1/jobs/${j.id}/files/spec.json`, "spec.json"), download(`/v1/jobs/${j.id}/files/timeseries.csv`, "timeseries.csv"),
          download(`/v1/jobs/${j.id}/files/log.txt`, "log.txt"))),
      h("details", {}, h("summary", {}, "Resolved spec (JSON)"), h("pre", {}, JSON.stringify(j.spec, null, 2))));
  };
  renderHead(job);
  if (!TERMINAL.has(job.state)) {
    results.append(h("p", { class: "help" }, "Results appear here when the job finishes."));
    watchJob(id, (j, event) => { if (state.view !== "job") return; renderHead(j); if (event === "end" || TERMINAL.has(j.state)) jobView(main, id); });
    return;
  }
  await renderResults(results, job);
}

async function renderResults(box, job) {
  const id = job.id;
  const [metricsR, tsR, imagesR, craterR] = await Promise.all([api(`/v1/jobs/${id}/metrics`), api(`/v1/jobs/${id}/timeseries`),
    api(`/v1/jobs/${id}/images`), api(`/v1/jobs/${id}/files/crater_profile.csv`)]);
  const metrics = metricsR.ok ? await metricsR.json() : null;
  const mBox = h("div", { id: "metrics" }, h("h3", {}, "Metrics"));
  mBox.append(metrics ? metricsTable(metrics) : h("p", { class: "help" }, "No metrics.json for this job."));
  const pBox = h("div", { id: "plots" }, h("h3", {}, "Time series"));
  if (tsR.ok) {
    const ts = parseCSV(await tsR.text());
    const probes = ts.cols.filter((c) => /pressure/.test(c) && c !== "impact_pressure");
    pBox.append(plotBox(ts, ["impact_pressure", "kinetic_energy", ...probes], job.spec.dimension));
    if (probes.length > 1) JetPlot.linePlot(pBox, { title: "Probe pressures", xLabel: "time", xUnit: "s", yLabel: "pressure", yUnit: "Pa",
      series: probes.map((c) => ({ name: c, x: ts.data.time, y: ts.data[c] })) });
  } else pBox.append(h("p", { class: "help" }, "No time series for this job."));
  const cBox = h("div", { id: "crater" });
  let profile = null;
  if (craterR.ok) { const p = parseCSV(await craterR.text()); profile = { r: p.data.radius_m, d: p.data.depth_m }; }
  else if (metrics?.scenario?.crater_profile) {
    const cp = metrics.scenario.crater_profile;
    profile = Array.isArray(cp) ? { r: cp.map((p) => p[0] ?? p.radius_m), d: cp.map((p) => p[1] ?? p.depth_m) } : { r: cp.radius_m, d: cp.depth_m };
  }
  if (profile) {
    cBox.append(h("h3", {}, "Crater profile"));
    JetPlot.linePlot(cBox, { title: "Crater depth below the surface vs distance from the jet axis", xLabel: "radius", xUnit: "m", yLabel: "depth", yUnit: "m",
      series: [{ name: "crater", x: profile.r, y: profile.d.map((v) => -Math.abs(v)) }] });
  } else if (job.scenario === "waterjet") cBox.append(h("h3", {}, "Crater profile"), h("p", { class: "help" }, "This service does not serve the crater profile; the crater numbers are in the metrics table."));
  const iBox = h("div", { id: "images" }, h("h3", {}, "Images"));
  const all = imagesR.ok ? (await imagesR.json()).items : [];
  const animation = all.find((im) => im.name === ANIMATION);
  const images = all.filter((im) => im !== animation);
  if (!all.length) iBox.append(h("p", { class: "help" }, "No images (the service may run with JETSPH_RENDER=false)."));
  const gallery = h("div", { class: "gallery" });
  for (const im of images) gallery.append(h("figure", {}, h("a", { href: im.url, target: "_blank" }, imageElement(im)), h("figcaption", {}, im.name)));
  iBox.append(gallery);
  const aBox = animation ? h("figure", { id: "animation" }, h("h3", {}, "Animation"), imageElement(animation),
    h("figcaption", { class: "help" }, "The run from start to end.")) : null;
  box.replaceChildren(h("h2", {}, "Results"), aBox, mBox, cBox, pBox, iBox);
}

const ANIMATION = "animation.gif";  // written beside the PNGs by the renderer, listed by /v1/jobs/{id}/images

/* An <img> of an image listed by the images endpoint (fetched with the API key when one is set). */
function imageElement(im) {
  const img = h("img", { alt: im.name.replace(/\.(png|gif)$/, "").replace(/_/g, " "), loading: "lazy" });
  if (apiKey()) api(im.url).then((r) => r.blob()).then((b) => { img.src = URL.createObjectURL(b); });
  else img.src = im.url;
  return img;
}

/* ---------- sweeps ---------- */
/* A sweep is POST /v1/sweeps {base, parameters: [{path, values}], mode, metrics}; when the service has no
   /v1/sweeps route the page runs the points as separate jobs and remembers them in this browser. */
const LOCAL_SWEEPS = "jetsph.localSweeps";
function localSweeps() { try { return JSON.parse(localStorage.getItem(LOCAL_SWEEPS) || "[]"); } catch { return []; } }
function saveLocalSweeps(list) { localStorage.setItem(LOCAL_SWEEPS, JSON.stringify(list.slice(-50))); }

function numericPaths(form) {
  return [...form.querySelectorAll("[data-kind='number']")].map((i) => i.dataset.path);
}

async function sweepsView(main) {
  await loadCatalogue();
  const box = h("section", { class: "card", id: "new-sweep" }, h("h2", {}, "New sweep"),
    h("p", { class: "help" }, "Vary one parameter of a base spec over a list of values; each value is one job. When they finish, the chosen metric is plotted against the parameter."));
  const listBox = h("section", { class: "card", id: "sweeps" }, h("h2", {}, "Sweeps"), h("div", { id: "sweep-list" }));
  main.replaceChildren(h("div", { class: "layout" }, box, listBox));
  const paramSel = h("select", { id: "sweep-param" });
  const valuesIn = h("input", { id: "sweep-values", name: "sweep values", type: "text", placeholder: "e.g. 100, 150, 200", "aria-describedby": "sweep-values-err" });
  valuesIn.unitHost = h("span", { class: "unit-control" });
  const err = h("div", { class: "field-error", id: "sweep-values-err", role: "alert" });
  const sweepStatus = h("div", { class: "submit-status", role: "status" });
  const ctl = buildJobForm(box, { submitLabel: "Start sweep", onSpec: (spec, form) => startSweep(spec, form) });
  const vary = h("fieldset", { class: "group", id: "sweep-vary" }, h("legend", {}, "Vary"),
    h("div", { class: "field" }, h("label", { for: "sweep-param" }, "Parameter"), paramSel),
    h("div", { class: "field" }, h("label", { for: "sweep-values" }, "Values"), h("div", { class: "input-row" }, valuesIn, valuesIn.unitHost), err), sweepStatus);
  /* The values are typed in the unit shown beside them, at first the parameter's unit on the form. */
  const syncUnit = () => {
    const input = ctl.getForm().querySelector(`[data-path="${paramSel.value}"]`);
    if (input) setUnit(valuesIn, input.dataset.si || "", Number(input.dataset.factor || 1));
  };
  paramSel.addEventListener("change", syncUnit);
  box.insertBefore(vary, box.children[2]);
  const syncParams = () => {
    const form = ctl.getForm();
    const prev = paramSel.value;
    paramSel.replaceChildren(...numericPaths(form).map((p) => {
      const unit = form.querySelector(`[data-path="${p}"]`).dataset.si;
      return h("option", { value: p }, p + (unit ? ` [${unit}]` : ""));
    }));
    if ([...paramSel.options].some((o) => o.value === prev)) paramSel.value = prev;
    else if ([...paramSel.options].some((o) => o.value === "jet_velocity")) paramSel.value = "jet_velocity";
    if (paramSel.value !== prev) syncUnit();   // keep a unit the user chose for the same parameter
  };
  new MutationObserver(syncParams).observe(box, { childList: true, subtree: false });
  box.addEventListener("change", (ev) => { if (ev.target.id === "scenario" || ev.target.id === "example") setTimeout(syncParams, 300); });
  syncParams();

  async function startSweep(base, form) {
    err.textContent = "";
    const values = valuesIn.value.split(/[\s,;]+/).filter(Boolean).map((v) => toSI(Number(v), valuesIn));
    if (values.length < 2 || values.some((v) => !isFinite(v))) { err.textContent = "⚠ give at least two numbers, separated by commas"; valuesIn.focus(); return; }
    const path = paramSel.value;
    const input = form.querySelector(`[data-path="${path}"]`);
    for (const v of values) {
      const msg = checkNumber({ value: String(v), dataset: Object.assign({}, input.dataset, { factor: "1" }) });
      if (msg) { err.textContent = `⚠ ${v} ${input.dataset.si || ""}: ${msg}`; return; }
    }
    if (path === "jet_velocity") base.driving_pressure = null;
    if (path === "driving_pressure") base.jet_velocity = null;
    sweepStatus.textContent = "Starting…";
    const resp = await api("/v1/sweeps", { method: "POST", json: { base, parameters: [{ path, values }], mode: "product" } });
    if (resp.ok) { const s = await resp.json(); location.hash = `#/sweeps/${s.id}`; return; }
    const body = await resp.json().catch(() => ({}));
    if (resp.status === 422) { clearErrors(form); const mapped = mapServerErrors(body.errors).map(([f, r]) => [f.replace(/^(base|points\.\d+)\./, ""), r]);
      const onSweep = mapped.filter(([f]) => /^(parameters|mode|points)\b/.test(f));
      if (onSweep.length) err.textContent = onSweep.map(([f, r]) => `⚠ ${f}: ${r}`).join(" · ");
      showErrors(form, mapped.filter(([f]) => !/^(parameters|mode|points)\b/.test(f)), "server"); sweepStatus.textContent = "Rejected (422)."; return; }
    if (resp.status !== 404 && resp.status !== 405) { sweepStatus.textContent = problemText(body, resp.status); return; }
    // No /v1/sweeps on this service: one job per value, remembered here.
    const points = [];
    for (const v of values) {
      const spec = JSON.parse(JSON.stringify(base)); setPath(spec, path, v);
      spec.title = `${base.title || base.scenario} · ${path}=${v}`;
      const r = await api("/v1/jobs", { method: "POST", json: spec });
      const b = await r.json().catch(() => ({}));
      if (!r.ok) { sweepStatus.textContent = `${path}=${v}: ${problemText(b, r.status)}`; if (r.status === 422) showErrors(form, mapServerErrors(b.errors), "server"); return; }
      points.push({ values: { [path]: v }, job_id: b.id });
    }
    const sweep = { id: "local-" + Date.now().toString(36), local: true, parameters: [path], title: base.title || base.scenario, points, created_at: new Date().toISOString() };
    saveLocalSweeps([...localSweeps(), sweep]);
    location.hash = `#/sweeps/${sweep.id}`;
  }

  const list = $("#sweep-list");
  const remote = await apiJSON("/v1/sweeps").catch(() => null);
  const items = [...(remote?.items || (Array.isArray(remote) ? remote : [])), ...localSweeps().reverse()];
  list.replaceChildren(items.length ? h("ul", {}, items.map((s) => h("li", {}, h("a", { href: `#/sweeps/${s.id}` }, `${s.title || s.id}`),
    ` — ${(s.parameters || []).map((p) => p.path || p).join(", ")} · ${(s.points || s.jobs || []).length || s.total || s.count || "?"} points${s.local ? " (run as separate jobs)" : ""}`)))
    : h("p", { class: "help" }, "No sweeps yet."));
}

/* The unit of a dotted spec path, from the scenario's JSON Schema descriptions. */
function paramUnit(path, scenario) {
  const schemas = state.scenarios ? (scenario && state.scenarios[scenario] ? [state.scenarios[scenario]] : Object.values(state.scenarios)) : [];
  for (const root of schemas) {
    let s = root, prop = null;
    for (const part of path.split(".")) {
      prop = s?.properties?.[part];
      if (!prop) break;
      s = classify(prop, root).s;
    }
    if (prop) return unitOf(s.description);
  }
  return "";
}

async function sweepView(main, id) {
  await loadCatalogue().catch(() => {});
  const box = h("section", { class: "card", id: "sweep" }, h("h2", {}, "Sweep " + id));
  main.replaceChildren(h("p", {}, h("a", { href: "#/sweeps" }, "← Sweeps")), box);
  let sweep = localSweeps().find((s) => s.id === id);
  if (!sweep) {
    try { sweep = await apiJSON(`/v1/sweeps/${encodeURIComponent(id)}`); } catch (e) { box.append(h("p", {}, e.message)); return; }
  }
  const rawPoints = sweep.points || sweep.jobs || [];
  const param = (sweep.parameters || []).map((p) => p.path || p)[0] || Object.keys(rawPoints[0]?.values || rawPoints[0]?.parameters || {})[0];
  const points = await Promise.all(rawPoints.map(async (p) => {
    const jobId = p.job_id || p.id || p.job?.id;
    const job = await apiJSON(`/v1/jobs/${jobId}`).catch(() => null);
    const value = (p.values || p.parameters || {})[param] ?? p[param];
    let metrics = null;   // the whole metrics.json, so that any metric can be plotted
    if (job?.state === "succeeded") metrics = await apiJSON(`/v1/jobs/${jobId}/metrics`).catch(() => null);
    if (!metrics) metrics = p.metrics || null;
    return { jobId, job, value, metrics, state: job?.state || p.state };
  }));
  points.forEach((p) => { p.flat = flatLeaves(p.metrics); });
  const keys = [...new Set(points.flatMap((p) => Object.keys(p.flat)))];
  const preferred = ["scenario.crater_depth_m", "scenario.peak_impact_pressure_pa", "scenario.excavated_ratio_percent", "run.steps"];
  const metricSel = h("select", { id: "sweep-metric" }, keys.map((k) => h("option", { value: k }, k)));
  metricSel.value = (keys.includes(state.sweepMetric) && state.sweepMetric) || preferred.find((k) => keys.includes(k)) || keys[0] || "";
  const done = points.filter((p) => TERMINAL.has(p.state)).length;
  const area = h("div", { id: "sweep-plot" }), table = h("div");
  const pUnit = paramUnit(param, sweep.points?.[0]?.scenario || points[0]?.job?.scenario);
  const pLabel = param + (pUnit ? ` [${pUnit}]` : "");  // the table's header; the plot picks a readable unit
  const draw = () => {
    const k = metricSel.value, unit = metricUnit(k.split(".").pop());
    const ok = points.filter((p) => p.flat[k] !== undefined).sort((a, b) => a.value - b.value);
    area.replaceChildren();
    if (ok.length) JetPlot.linePlot(area, { title: `${k} vs ${param}`, xLabel: param, xUnit: pUnit, yLabel: k, yUnit: unit, markers: true,
      series: [{ name: k, x: ok.map((p) => p.value), y: ok.map((p) => p.flat[k]) }] });
    else area.append(h("p", { class: "help" }, "No finished points yet."));
    table.replaceChildren(h("table", { class: "jobs sweep-table" }, h("thead", {}, h("tr", {}, h("th", {}, pLabel), h("th", {}, "State"), h("th", {}, k + (unit ? ` [${unit}]` : "")), h("th", {}, "Job"))),
      h("tbody", {}, points.map((p) => h("tr", { "data-state": p.state }, h("td", { class: "num" }, fmtNum(p.value)), h("td", {}, stateBadge(p.state || "?")),
        h("td", { class: "num" }, p.flat[k] !== undefined ? fmtNum(p.flat[k]) : "—"), h("td", {}, h("a", { href: `#/jobs/${p.jobId}` }, p.jobId)))))));
  };
  metricSel.addEventListener("change", () => { state.sweepMetric = metricSel.value; draw(); });
  box.append(h("p", {}, `${sweep.title || ""} — ${param} over ${points.length} values; ${done} of ${points.length} finished.`,
    sweep.local ? h("span", { class: "help" }, " (this service has no /v1/sweeps: the points run as separate jobs, listed in this browser only)") : null),
    sweep.local ? null : h("div", { class: "actions" }, download(`/v1/sweeps/${encodeURIComponent(id)}/table.csv`, "table.csv"),
      done < points.length ? h("button", { type: "button", class: "cancel", onclick: async () => {
        const r = await api(`/v1/sweeps/${encodeURIComponent(id)}`, { method: "DELETE" });
        if (!r.ok) showBanner("Cancel sweep: HTTP " + r.status); sweepView(main, id);
      } }, "Cancel the remaining points") : null),
    h("div", { class: "row" }, h("label", { for: "sweep-metric" }, "Metric: "), metricSel), area, table);
  draw();
  if (done < points.length) { const t = setTimeout(() => { if (location.hash === `#/sweeps/${id}`) sweepView(main, id); }, 3000); state.sweepTimer = t; }
}

/* ---------- router ---------- */
async function route() {
  stopStreams(); clearTimeout(state.sweepTimer);
  const main = $("#main"), hash = location.hash.replace(/^#/, "") || "/";
  let m;
  document.querySelectorAll("nav a").forEach((a) => a.removeAttribute("aria-current"));
  try {
    if ((m = hash.match(/^\/jobs\/([^/]+)$/))) { state.view = "job"; await jobView(main, decodeURIComponent(m[1])); }
    else if ((m = hash.match(/^\/compare\/([^/]*)$/))) { state.view = "compare"; await compareView(main, decodeURIComponent(m[1]).split(",").filter(Boolean)); }
    else if ((m = hash.match(/^\/sweeps\/([^/]+)$/))) { state.view = "sweep"; $("[data-nav=sweeps]").setAttribute("aria-current", "page"); await sweepView(main, decodeURIComponent(m[1])); }
    else if (hash === "/sweeps") { state.view = "sweeps"; $("[data-nav=sweeps]").setAttribute("aria-current", "page"); await sweepsView(main); }
    else { state.view = "home"; $("[data-nav=home]").setAttribute("aria-current", "page"); await homeView(main); }
  } catch (e) {
    main.replaceChildren(h("section", { class: "card" }, h("h2", {}, "Cannot load"), h("p", {}, e.message)));
  }
}

async function health() {
  try { const r = await fetch("/healthz"); const b = await r.json(); $("#health").textContent = `· v${b.version}, ${b.workers} worker(s)`; } catch { /* offline */ }
}

window.addEventListener("hashchange", route);
window.addEventListener("DOMContentLoaded", () => {
  $("#api-key").value = apiKey();
  $("#api-key-save").addEventListener("click", () => {
    localStorage.setItem("jetsph.apiKey", $("#api-key").value.trim()); state.scenarios = null; showBanner(""); route();
  });
  health();
  route();
});
