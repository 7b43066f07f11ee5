// The studio's page: controls made from the server's description of the style fields, the
// painting streamed a layer at a time into an inline SVG, plot estimate, play and downloads.
"use strict";

const $ = (selector) => document.querySelector(selector);
const NS = 'xmlns="http://www.w3.org/2000/svg" ' +
  'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" ' +
  'xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"';

const studio = {
  setup: null, photo: null, painting: null, job: null, controller: null,
  session: crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2),
  arrived: [], refining: 0, player: null, style: "impressionist",
};
window.studio = studio;  // what the page knows, for a look from the console

function message(text, kind = "error") {
  const box = $("#message");
  box.textContent = text;
  box.className = kind;
  box.hidden = !text;
}

function status(text) { $("#status").textContent = text; }

// The long requests under way (a plot estimate, a download being made), each said with the
// seconds it has taken so far, so that the page never looks frozen while it waits.
const works = new Map();

function showWorks() {
  const box = $("#working");
  const now = performance.now();
  box.textContent = Array.from(works.values(), (work) =>
    `${work.what}… ${Math.floor((now - work.since) / 1000)} s`).join("; ");
  box.hidden = works.size === 0;
}

// Say that `what` is under way; the function returned says that it is over.
function working(what) {
  const key = Symbol(what);
  works.set(key, { what, since: performance.now() });
  showWorks();
  return () => { works.delete(key); showWorks(); };
}

setInterval(() => { if (works.size) showWorks(); }, 1000);

async function call(path, options = {}) {
  const response = await fetch(path, options);
  if (!response.ok) {
    let text = `${response.status} ${response.statusText}`;
    try { text = (await response.json()).error || text; } catch (e) { /* not JSON */ }
    throw new Error(text);
  }
  return response;
}

function debounce(action, ms) {
  let timer = null;
  return () => { clearTimeout(timer); timer = setTimeout(action, ms); };
}

// ---- Controls, from the server's description of the style's fields ----

function element(tag, attributes = {}, text = "") {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  if (text) node.textContent = text;
  return node;
}

// A field's label where its name alone would say too little or say it twice.
const LABELS = { emphasis: "emphasis strength" };

function label(field) { return LABELS[field.name] || field.name.replaceAll("_", " "); }

function control(field) {
  const id = `field-${field.name}`;
  const row = element("div", { class: "field" });
  row.append(element("label", { for: id }, label(field)));
  let input;
  if (field.kind === "choice") {
    input = element("select", { id });
    for (const choice of field.choices) input.append(element("option", { value: choice }, choice));
  } else if (field.kind === "number" || field.kind === "integer") {
    const step = field.kind === "integer" ? "1" : (field.high - field.low <= 2 ? "0.01" : "any");
    input = element("input", { id, type: "number", min: field.low, max: field.high, step });
    if (field.high - field.low <= 16) {  // a short range gets a slider as well
      const slider = element("input", { type: "range", min: field.low, max: field.high,
        step: field.high - field.low <= 2 ? "0.01" : "0.05", "aria-label": field.name });
      slider.addEventListener("input", () => { input.value = slider.value; });
      slider.addEventListener("change", () => input.dispatchEvent(new Event("change")));
      input.addEventListener("input", () => { slider.value = input.value; });
      input.slider = slider;
      row.append(slider);
    }
  } else if (field.kind === "color") {
    input = element("input", { id, type: "color" });
  } else {  // radii (a list) and text
    input = element("input", { id, type: "text" });
  }
  input.dataset.field = field.name;
  input.dataset.fieldKind = field.kind;
  input.field = field;
  row.append(input);
  const range = field.kind === "number" || field.kind === "integer" || field.kind === "radii"
    ? `${field.low_inclusive ? "[" : "("}${field.low}, ${field.high}]` : "";
  if (range) input.title = `${field.name} in ${range}`;
  input.problem = element("p", { class: "field-error", role: "alert" });
  input.problem.hidden = true;
  row.append(input.problem);
  return row;
}

// A field of the option table (the command line's option of the same name).
function optionControl(option) {
  const id = option.flag.slice(2);
  const row = element("div", { class: "field" });
  row.append(element("label", { for: id }, option.unit ? `${option.label} ${option.unit}`
    : option.label));
  let input;
  if (option.kind === "flag") {
    input = element("input", { id, type: "checkbox" });
  } else if (option.kind === "toggle") {
    input = element("select", { id });
    for (const value of ["auto", "on", "off"]) input.append(element("option", { value }, value));
  } else {
    input = element("input", { id, type: option.kind === "number" ? "number" : "text",
      placeholder: option.example });
    if (option.kind === "number") Object.assign(input, { min: "0", step: "any" });
    if (option.high !== null) input.max = option.high;
  }
  if (option.default !== null && option.kind !== "flag") input.value = option.default;
  input.title = option.help;
  input.option = option;
  input.dataset.option = option.name;
  if (option.group !== "paint") input.dataset.plot = "";
  row.append(input);
  return row;
}

// The fields of one group of options: name -> value as typed ("on" for a ticked box).
function optionValues(group) {
  const values = {};
  for (const input of document.querySelectorAll("[data-option]")) {
    if (input.option.group !== group) continue;
    values[input.option.name] = input.type === "checkbox" ? (input.checked ? "on" : "")
      : input.value.trim();
  }
  return values;
}

// The same fields as command-line words (those left at their defaults left out).
function optionWords(group) {
  const words = [];
  for (const input of document.querySelectorAll("[data-option]")) {
    const option = input.option;
    if (option.group !== group) continue;
    const text = input.value.trim();
    if (option.kind === "flag") {
      if (input.checked) words.push(option.flag);
    } else if (option.kind === "toggle") {
      if (text !== "auto") words.push(text === "on" ? option.flag : `--no-${option.flag.slice(2)}`);
    } else if (text !== "" && text !== String(option.default ?? "")) {
      words.push(`${option.flag} ${shellWord(text)}`);
    }
  }
  return words;
}

function number(value) { return Number(value).toLocaleString("en"); }

// What is wrong with a field's value, in the person's words ("" if nothing).
function problem(input) {
  const field = input.field;
  const text = input.value.trim();
  const kind = field.kind;
  if (kind !== "number" && kind !== "integer" && kind !== "radii") return "";
  const parts = kind === "radii" ? text.split(/[\s,]+/).filter(Boolean) : [text];
  const what = label(field);
  const range = field.low_inclusive
    ? `between ${number(field.low)} and ${number(field.high)}`
    : `over ${number(field.low)} and at most ${number(field.high)}`;
  if (!parts.length || parts.some((part) => part === "" || isNaN(Number(part)))) {
    return `${what} must be ${kind === "radii" ? "brush radii, each" : "a number"} ${range};` +
      ` you typed "${text}"`;
  }
  for (const part of parts) {
    const value = Number(part);
    const below = field.low_inclusive ? value < field.low : value <= field.low;
    if (below || value > field.high) {
      return `${what} must be ${kind === "radii" ? "radii " : ""}${range}; you typed ${part}`;
    }
    if (kind === "integer" && !Number.isInteger(value)) {
      return `${what} must be a whole number ${range}; you typed ${part}`;
    }
  }
  return "";
}

// Each field's problem shown beside it; true if every field is fine.
function checkFields() {
  let fine = true;
  for (const input of document.querySelectorAll("[data-field]")) {
    const text = problem(input);
    input.problem.textContent = text;
    input.problem.hidden = !text;
    input.setAttribute("aria-invalid", text ? "true" : "false");
    fine &&= !text;
  }
  return fine;
}

function setStyle(values) {
  // The name and description have no control: they go with the style chosen or loaded.
  studio.about = { name: values.name, description: values.description };
  for (const input of document.querySelectorAll("[data-field]")) {
    const value = values[input.dataset.field];
    input.value = Array.isArray(value) ? value.join(", ") : value;
    if (input.slider) input.slider.value = input.value;
  }
}

function readStyle() {
  const values = { ...studio.about };
  for (const input of document.querySelectorAll("[data-field]")) {
    const text = input.value.trim();
    const kind = input.dataset.fieldKind;
    let value = text;
    if ((kind === "number" || kind === "integer") && text !== "" && !isNaN(Number(text))) {
      value = Number(text);
    } else if (kind === "radii") {
      const parts = text.split(/[\s,]+/).filter(Boolean);
      value = parts.every((p) => !isNaN(Number(p))) ? parts.map(Number) : text;
    }
    values[input.dataset.field] = value;
  }
  return values;
}


// ---- The photo ----

async function openPhoto(request) {
  message("");
  status("reading the photo…");
  try {
    const info = await (await call(...request)).json();
    setPhoto(info);
  } catch (error) {
    message(error.message);
    status(studio.photo ? "the photo before is still open" : "no photo");
  }
}

function uploadPhoto(file) {
  if (!file) return;
  openPhoto([`/api/photo?name=${encodeURIComponent(file.name)}`, { method: "POST", body: file }]);
}

function setPhoto(info) {
  studio.photo = info;
  const menu = $("#example");
  menu.querySelector("option.uploaded")?.remove();
  if (info.example) {
    menu.value = info.example;
  } else {  // the menu says what is open: the person's own photo
    menu.prepend(element("option", { class: "uploaded", value: "", disabled: "" }, info.name));
    menu.value = "";
  }
  $("#source").src = `/api/photo/${info.id}.png`;
  $("#placeholder").hidden = true;
  $("#stage").style.aspectRatio = `${info.width} / ${info.height}`;
  $("#photo-info").textContent = `${info.name}: ${info.width} x ${info.height}` +
    (info.note ? ` (${info.note})` : "");
  paint();
}

async function sendFile(path, file) {
  // A file's bytes, never its path: the server reads what the page sends.
  const response = await call(`${path}?name=${encodeURIComponent(file.name)}`,
    { method: "POST", body: file });
  return response.json();
}

// ---- Painting, streamed a layer at a time ----

function parseSvg(markup) {
  const doc = new DOMParser().parseFromString(markup, "image/svg+xml");
  const error = doc.querySelector("parsererror");
  if (error) throw new Error("the painting's markup did not parse");
  return document.importNode(doc.documentElement, true);
}

async function paint() {
  if (!studio.photo) return;
  if (!checkFields()) {
    status("a value needs fixing");
    return;
  }
  stopPlaying();
  if (studio.controller) studio.controller.abort();
  const controller = new AbortController();
  studio.controller = controller;
  studio.painting = null;
  studio.arrived = [];
  studio.refining = 0;
  setDownloads(false);
  $("#layers tbody").replaceChildren();
  $("#painting").dataset.state = "painting";
  message("");
  status("painting…");
  studio.layerCount = null;
  const settings = { session: studio.session, photo: studio.photo.id, style: readStyle(),
    ...optionValues("paint"), emphasis: $("#emphasis").value || null };
  settings.words = optionWords("paint");
  try {
    const body = JSON.stringify({ ...settings, words: undefined });
    const response = await call("/api/paint", { method: "POST", body,
      headers: { "Content-Type": "application/json" }, signal: controller.signal });
    const reader = response.body.getReader();
    const decoder = new TextDecoder();
    let buffer = "";
    const watch = watchStream(controller);
    try {
      for (;;) {
        const { value, done } = await reader.read().catch((error) => {
          if (controller.signal.aborted) throw error;
          throw new Error(`${BROKEN} (${error.message}); change a control to paint again`);
        });
        if (controller !== studio.controller) return;
        if (done) break;
        watch.heard();
        buffer += decoder.decode(value, { stream: true });
        const lines = buffer.split("\n");
        buffer = lines.pop();
        for (const line of lines) if (line) take(JSON.parse(line), settings);
      }
    } finally {
      watch.stop();
    }
    if ($("#painting").dataset.state === "painting") {
      throw new Error(`${BROKEN} before the painting was done; change a control to paint ` +
        "again");
    }
  } catch (error) {
    if (controller.signal.aborted) return;  // a newer painting took its place
    $("#painting").dataset.state = "error";
    message(error.message);
    status("not painted");
  }
}

const BROKEN = "the studio's stream broke off";

// The server sends a line at least every 2 s while it paints: a stream silent for
// STALL_SECONDS has stopped, and the page says so (until it speaks again).
const STALL_SECONDS = 10;

function watchStream(controller) {
  let last = performance.now();
  let said = "";
  const timer = setInterval(() => {
    const silent = (performance.now() - last) / 1000;
    if (controller !== studio.controller || silent < STALL_SECONDS) return;
    said = `the studio has sent nothing for ${Math.floor(silent)} s: the painting may have ` +
      "stopped; change a control to paint again";
    message(said);
    $("#painting").dataset.stalled = "";
  }, 1000);
  return {
    heard() {
      last = performance.now();
      if (!said) return;
      if ($("#message").textContent === said) message("");
      said = "";
      delete $("#painting").dataset.stalled;
    },
    stop() { clearInterval(timer); },
  };
}

function take(event, settings) {
  const painting = $("#painting");
  if (event.type === "start") {
    studio.job = event.job;
    studio.layerCount = event.layers;
    painting.dataset.job = event.job;
    painting.replaceChildren(parseSvg(event.markup));
    status(`painting layer 1 of ${event.layers}…`);
  } else if (event.type === "layer") {
    const group = parseSvg(`<svg ${NS}>${event.markup}</svg>`).firstElementChild;
    painting.firstElementChild.append(group);
    studio.arrived.push(event.number);
    const row = element("tr");
    for (const cell of [event.number, `${event.radius}px`, event.strokes.toLocaleString(),
      `${event.seconds.toFixed(2)} s`]) row.append(element("td", {}, String(cell)));
    $("#layers tbody").append(row);
    if (event.number < studio.layerCount) {
      status(`painting layer ${event.number + 1} of ${studio.layerCount}…`);
    }
  } else if (event.type === "working") {  // a long layer, or refining: the seconds so far
    const next = Math.min(studio.arrived.length + 1, studio.layerCount);
    const seconds = Math.floor(event.seconds);
    status(studio.refining ? `refining (${number(studio.refining)} moves)… ${seconds} s`
      : `painting layer ${next} of ${studio.layerCount}… ${seconds} s`);
  } else if (event.type === "refining") {
    studio.refining = event.moves;
    status(`refining (${number(event.moves)} moves)…`);
  } else if (event.type === "refined") {  // the refined layers in place of those painted
    const svg = painting.firstElementChild;
    for (const group of [...svg.children].filter((child) => child.id.startsWith("layer"))) {
      group.remove();
    }
    for (const markup of event.markup) {
      svg.append(parseSvg(`<svg ${NS}>${markup}</svg>`).firstElementChild);
    }
    const rows = $("#layers tbody").children;  // each layer's strokes, as refined
    event.strokes.forEach((count, i) => {
      if (rows[i]) rows[i].children[2].textContent = count.toLocaleString();
    });
  } else if (event.type === "cancelled") {  // by the studio, not by this page
    painting.dataset.state = "cancelled";
    message("the studio stopped this painting; change a control to paint again");
    status("not painted");
  } else if (event.type === "done") {
    studio.painting = event.painting;
    studio.settings = settings;
    studio.stem = event.stem;
    painting.dataset.state = "done";
    painting.dataset.painting = event.painting;
    const seconds = event.seconds.toFixed(event.seconds < 10 ? 2 : 1);
    status(`done: ${number(event.strokes)} strokes in ${seconds} s`);
    setDownloads(true);
    showCommand();
    estimate();
  } else if (event.type === "error") {
    painting.dataset.state = "error";
    message(event.message);
    status("not painted");
  }
}

const repaint = debounce(paint, 150);

// ---- Print, plot and downloads ----

function plotQuery() {
  return new URLSearchParams({ ...optionValues("print"), ...optionValues("plot"),
    pen_file: studio.penFile ? studio.penFile.id : "" }).toString();
}

// Pens, a pen file or a fill pen make the painting a plot.
function hasPlot() {
  return Boolean(studio.penFile) || Array.from(document.querySelectorAll("[data-option]"))
    .some((input) => input.option.makes_plot && input.value.trim());
}

// The download buttons (and play) are there once a painting is; the plot's only with a plot.
function setDownloads(ready) {
  for (const button of document.querySelectorAll("button[data-download]")) {
    button.disabled = !ready || (button.dataset.download === "plot" && !hasPlot());
  }
  $("#play").disabled = !ready;
}

async function download(kind) {
  if (!studio.painting) return;
  message("");
  const finished = working(`making the ${DOWNLOAD_NAMES[kind]}`);
  try {
    const response = await call(`/api/download/${studio.painting}/${kind}?${plotQuery()}`);
    const name = /filename="([^"]+)"/.exec(response.headers.get("Content-Disposition"))[1];
    const url = URL.createObjectURL(await response.blob());
    const link = element("a", { href: url, download: name });
    document.body.append(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60000);
  } catch (error) {
    message(error.message);
  } finally {
    finished();
  }
}

const DOWNLOAD_NAMES = { svg: "SVG", pdf: "PDF", png: "PNG", json: "stroke data",
  plot: "plot SVG", toml: "style file" };

function minutes(seconds) {
  return seconds < 60 ? `${seconds.toFixed(0)} s` : seconds < 3600
    ? `${(seconds / 60).toFixed(0)} min` : `${(seconds / 3600).toFixed(1)} h`;
}

async function estimate() {
  const box = $("#estimate");
  const previews = $("#pen-previews");
  if (!studio.painting) return;
  const asked = (studio.estimates = (studio.estimates || 0) + 1);  // only the latest is shown
  studio.estimating?.();  // an estimate asked before is no longer waited for
  const finished = studio.estimating = working("estimating the plot");
  box.classList.add("stale");
  try {
    const plot = await (await call(`/api/plot/${studio.painting}?${plotQuery()}`)).json();
    if (asked !== studio.estimates) return;
    const lines = [];
    if (plot.lines.length) {
      lines.push(`pen down ${(plot.down_mm / 1000).toFixed(2)} m, about ` +
        `${minutes(plot.seconds)}`);
    } else {
      lines.push("Give pens or a fill pen for a plot's estimate.");
    }
    if (plot.travel) {
      lines.push(`pen-up travel ${(plot.travel.before_mm / 1000).toFixed(2)} m as painted, ` +
        `${(plot.travel.after_mm / 1000).toFixed(2)} m in plot order`);
    }
    box.replaceChildren(...lines.map((line) => element("p", {}, line)));
    box.title = plot.lines.join("\n");
    previews.replaceChildren(...plot.pens.map((pen) => {
      const figure = element("figure");
      figure.append(element("img", { src: pen.preview, alt: pen.name }));
      figure.append(element("figcaption", {}, `${pen.name} ${pen.color || ""}: ` +
        `${(pen.down_mm / 1000).toFixed(2)} m, ${minutes(pen.seconds)}`));
      return figure;
    }));
  } catch (error) {
    if (asked !== studio.estimates) return;
    box.replaceChildren(element("p", { class: "error" }, error.message));
    previews.replaceChildren();
  } finally {
    finished();
    if (asked === studio.estimates) box.classList.remove("stale");
  }
}

// A word as a POSIX shell reads it back: quoted when it holds anything but safe characters.
function shellWord(text) {
  const word = String(text);
  return /^[\w@%+=:,./-]+$/.test(word) ? word : `'${word.replaceAll("'", "'\\''")}'`;
}

function showCommand() {
  const s = studio.settings;
  const file = (suffix) => shellWord(`${studio.stem}${suffix}`);
  const photo = studio.photo.example ? `--example ${studio.photo.example}`
    : shellWord(studio.photo.name);
  const common = [`painterly-vec paint ${photo} --style ${file(".toml")}`, ...s.words,
    s.emphasis && `--emphasis ${s.emphasis}`, ...optionWords("print")].filter(Boolean)
    .join(" ");
  const plot = [studio.penFile && `--pens ${shellWord(studio.penFile.name)}`,
    ...optionWords("plot")].filter(Boolean).join(" ");
  $("#command").textContent = `${common} -o ${file(".svg")} --png ${file(".png")} ` +
    `--pdf ${file(".pdf")} --json ${file(".json")}` +
    (hasPlot() ? `\n${common} -o ${file("-plot.svg")} ${plot}` : "");
}

// ---- Play: the strokes drawn again in their painted order ----

function playRate() { return Math.round(10 ** Number($("#play-speed").value)); }

function stopPlaying() {
  const player = studio.player;
  if (!player) return;
  cancelAnimationFrame(player.frame);
  player.svg.classList.remove("playing");
  for (const stroke of player.strokes) stroke.classList.remove("shown");
  studio.player = null;
  $("#play").textContent = "Play";
}

function play() {
  if (studio.player) { stopPlaying(); return; }
  const svg = $("#painting svg");
  if (!svg) return;
  const strokes = Array.from(svg.querySelectorAll(":scope > g:not(#canvas) > *"));
  const player = { svg, strokes, shown: 0, due: 0, last: performance.now(), frame: 0 };
  studio.player = player;
  svg.classList.add("playing");
  $("#play").textContent = "Stop";
  const step = (now) => {
    player.due += (now - player.last) / 1000 * playRate();
    player.last = now;
    const until = Math.min(strokes.length, Math.floor(player.due));
    for (; player.shown < until; player.shown++) strokes[player.shown].classList.add("shown");
    if (player.shown >= strokes.length) { stopPlaying(); return; }
    player.frame = requestAnimationFrame(step);
  };
  player.frame = requestAnimationFrame(step);
}

// ---- Wiring ----

function split() {
  const painted = Number($("#split").value);
  $("#painting").style.clipPath = `inset(0 ${100 - painted}% 0 0)`;
  $("#divider").style.left = `${painted}%`;
}

async function start() {
  const setup = await (await call("/api/setup")).json();
  studio.setup = setup;
  const fields = $("#fields");
  for (const field of setup.fields) {
    if (field.name !== "name" && field.name !== "description") fields.append(control(field));
  }
  for (const style of setup.styles) $("#style").append(element("option", { value: style.key },
    style.key));
  for (const name of setup.examples) $("#example").append(element("option", { value: name },
    name));
  for (const option of setup.options) $(`#${option.group}-options`).append(optionControl(option));
  // The seed's dice, the pen sets offered and the pen file go beside their fields.
  $("#seed").after(element("button", { id: "dice", type: "button", title: "another seed" },
    "new"));
  const sets = element("datalist", { id: "pen-sets" });
  for (const name of setup.pen_sets) sets.append(element("option", { value: name }));
  $("#pens").setAttribute("list", "pen-sets");
  $("#pens").after(sets);
  $("#pens").closest(".field").after($("#pen-file-field"), $("#pen-file-info"));
  $("#style").value = studio.style;
  setStyle(setup.styles.find((s) => s.key === studio.style).values);
  $("#photo-info").textContent = `up to ${(setup.max_pixels / 1e6).toLocaleString()} megapixels`;
  $("#play-rate").textContent = `${playRate()} strokes/s`;
  split();

  fields.addEventListener("change", repaint);
  $("#paint-options").addEventListener("change", repaint);
  $("#emphasis").addEventListener("change", repaint);
  $("#style").addEventListener("change", () => {
    setStyle(setup.styles.find((s) => s.key === $("#style").value).values);
    repaint();
  });
  $("#style-file").addEventListener("change", async (event) => {
    const file = event.target.files[0];
    event.target.value = "";
    if (!file) return;
    try {
      const values = await sendFile("/api/style", file);
      // The file joins the list of styles, chosen, so that it can be chosen again.
      setup.styles = setup.styles.filter((s) => s.key !== `file: ${file.name}`);
      setup.styles.push({ key: `file: ${file.name}`, values });
      $("#style").querySelector(`option[value="file: ${CSS.escape(file.name)}"]`)?.remove();
      $("#style").append(element("option", { value: `file: ${file.name}` }, file.name));
      $("#style").value = `file: ${file.name}`;
      setStyle(values);
      message(`style ${file.name} loaded`, "info");
      repaint();
    } catch (error) {
      message(error.message);
    }
  });
  $("#dice").addEventListener("click", () => {
    $("#seed").value = Math.floor(Math.random() * 1e6);
    repaint();
  });
  $("#photo-file").addEventListener("change", (event) => {
    uploadPhoto(event.target.files[0]);
    event.target.value = "";
  });
  for (const zone of [$("#drop"), $("#stage")]) {
    zone.addEventListener("dragover", (event) => { event.preventDefault(); });
    zone.addEventListener("drop", (event) => {
      event.preventDefault();
      uploadPhoto(event.dataTransfer.files[0]);
    });
  }
  $("#open-example").addEventListener("click", () =>
    openPhoto([`/api/example/${encodeURIComponent($("#example").value)}`, { method: "POST" }]));
  const replot = debounce(() => {
    estimate();
    if (studio.painting) { showCommand(); setDownloads(true); }
  }, 200);
  for (const input of document.querySelectorAll("[data-plot]")) {
    input.addEventListener("change", replot);
  }
  const setPenFile = (file) => {
    studio.penFile = file;
    $("#pen-file-clear").hidden = !file;
    $("#pen-file-info").hidden = !file;
    if (file) {
      $("#pens").value = "";
      $("#pen-file-info").textContent = `${file.name}: ` +
        file.pens.map((pen) => `${pen.name} ${pen.color}`).join(", ");
    }
    replot();
  };
  $("#pen-file").addEventListener("change", async (event) => {
    const file = event.target.files[0];
    event.target.value = "";
    if (!file) return;
    try {
      setPenFile(await sendFile("/api/pens", file));
    } catch (error) {
      message(error.message);
    }
  });
  $("#pen-file-clear").addEventListener("click", () => setPenFile(null));
  $("#pens").addEventListener("input", () => { if (studio.penFile) setPenFile(null); });
  for (const button of document.querySelectorAll("button[data-download]")) {
    button.addEventListener("click", () => download(button.dataset.download));
  }
  $("#split").addEventListener("input", split);
  $("#play").addEventListener("click", play);
  $("#play-speed").addEventListener("input", () => {
    $("#play-rate").textContent = `${playRate()} strokes/s`;
  });
  status("ready");
  if (setup.photo) setPhoto(setup.photo);
}

start().catch((error) => message(error.message));
