// cellwatch view: plays a dumped run back in 3-D (three.js, embedded in the page by `cellwatch view`).
// The run's data is the page's JSON element (see tools/view_command.cpp for its keys; meshes are
// {v: [x,y,z,...] in millimetres, f: [i,j,k,...]}). Nothing is fetched: three.js comes from the
// page's own text, imported through a blob URL.
const threeText = document.getElementById("three-source").textContent;
const THREE = await import(URL.createObjectURL(new Blob([threeText], { type: "text/javascript" })));

const run = JSON.parse(document.getElementById("run-data").textContent);
const cycles = run.cycles;

// Colours follow `cellwatch picture`: red holds a true object, violet a pseudo-object.
const COLOURS = {
  clip: 0x888888, space: 0x9cc7ee, sensor: 0x111111, frustum: 0x333333,
  object: 0xd62728, pseudo: 0x8e44ad, robot: 0x7f7f7f, unknown: 0xe4572e,
  known: 0xf39c12, zone: 0x2f6fdf, zoneHit: 0xff2020, line: 0x111111,
};
const LAYERS = [
  { key: "clip", label: "clip box", colour: COLOURS.clip },
  { key: "space", label: "surveilled space S", colour: COLOURS.space },
  { key: "sensors", label: "sensors and frusta", colour: COLOURS.sensor },
  { key: "fused", label: run.truth ? "obstacles (true object inside)" : "fused objects", colour: run.truth ? COLOURS.object : COLOURS.unknown },
  { key: "pseudo", label: "pseudo-objects (no true object)", colour: COLOURS.pseudo, truthOnly: true },
  { key: "known", label: "known volumes", colour: COLOURS.known },
  { key: "zones", label: "safety zones", colour: COLOURS.zone },
  { key: "closest", label: "closest pair", colour: COLOURS.line },
];

// ---- scene ---------------------------------------------------------------------------------------
const host = document.getElementById("scene");
const message = document.getElementById("message");
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f5f7);
  host.appendChild(renderer.domElement);
} catch (e) {
  renderer = null;
  message.textContent = "WebGL is not available: the scene is built but cannot be drawn (" + e.message + ")";
}
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 200);
camera.up.set(0, 0, 1);  // the cell's z is up
scene.add(new THREE.AmbientLight(0xffffff, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(0.4, -0.6, 1);
scene.add(sun);

const groups = {};
for (const layer of LAYERS) {
  groups[layer.key] = new THREE.Group();
  groups[layer.key].name = layer.key;
  scene.add(groups[layer.key]);
}

function geometryOf(mesh) {
  const g = new THREE.BufferGeometry();
  const v = new Float32Array(mesh.v.length);
  for (let i = 0; i < v.length; ++i) v[i] = mesh.v[i] / 1000;
  g.setAttribute("position", new THREE.BufferAttribute(v, 3));
  g.setIndex(mesh.f);
  return g;
}

// A convex polytope: translucent faces (flat shaded) and its edges. Later layers draw over earlier
// ones (order), so objects inside the zones stay visible.
function polytope(mesh, colour, opacity, edgeOpacity = 0.9, order = 0, edgeAngle = 15) {
  const g = geometryOf(mesh);
  const faces = new THREE.Mesh(g, new THREE.MeshLambertMaterial({
    color: colour, transparent: opacity < 1, opacity, flatShading: true, side: THREE.DoubleSide, depthWrite: opacity >= 1,
  }));
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g, edgeAngle),
    new THREE.LineBasicMaterial({ color: colour, transparent: edgeOpacity < 1, opacity: edgeOpacity }));
  faces.renderOrder = edges.renderOrder = order;
  const o = new THREE.Group();
  o.add(faces, edges);
  return o;
}

function clear(group) {
  for (const child of [...group.children]) {
    child.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      if (o.material) o.material.dispose();
    });
    group.remove(child);
  }
}

// ---- the cell (fixed over the run) ---------------------------------------------------------------
const bounds = new THREE.Box3();
if (run.cell) {
  const box = run.cell.clip_box;
  const b3 = new THREE.Box3(new THREE.Vector3(...box.min), new THREE.Vector3(...box.max));
  groups.clip.add(new THREE.Box3Helper(b3, COLOURS.clip));
  bounds.union(b3);
  groups.space.add(polytope(run.cell.surveilled_space, COLOURS.space, 0.12, 0.5));
  for (const s of run.cell.sensors) {
    const sensor = new THREE.Group();
    sensor.name = s.name;
    // The camera body: a small box oriented with the sensor (z along the view).
    const R = s.rotation;
    const m = new THREE.Matrix4().set(R[0][0], R[0][1], R[0][2], s.position[0], R[1][0], R[1][1], R[1][2], s.position[1],
      R[2][0], R[2][1], R[2][2], s.position[2], 0, 0, 0, 1);
    const body = new THREE.Mesh(new THREE.BoxGeometry(0.12, 0.08, 0.1), new THREE.MeshLambertMaterial({ color: COLOURS.sensor }));
    body.applyMatrix4(m);
    sensor.add(body);
    const frustum = new THREE.LineSegments(new THREE.EdgesGeometry(geometryOf(s.frustum), 1),
      new THREE.LineBasicMaterial({ color: COLOURS.frustum, transparent: true, opacity: 0.35 }));
    sensor.add(frustum);
    groups.sensors.add(sensor);
  }
}

// ---- one cycle -----------------------------------------------------------------------------------
let current = -1;
const state = { index: -1, frame: null, fused: 0, obstacles: 0, pseudo: 0, robot: 0, unknown: 0, known: 0, zones: 0,
  sensors: 0, closest_line: false, webgl: renderer !== null, cycles: cycles.length };

// The dump's object classes (tools/object_class.h) as the page's colours: robot-adjacent
// leftovers and robot pieces hold only the robot.
const KIND_OF_CLASS = { object: "object", pseudo: "pseudo", robot_adjacent: "robot", robot_piece: "robot", unknown: "unknown" };

function show(index) {
  index = Math.max(0, Math.min(cycles.length - 1, index));
  if (index === current || cycles.length === 0) return;
  current = index;
  const c = cycles[index];
  for (const key of ["fused", "pseudo", "known", "zones", "closest"]) clear(groups[key]);
  const tally = { object: 0, pseudo: 0, robot: 0, unknown: 0 };
  c.fused.forEach((o, j) => {
    const kind = KIND_OF_CLASS[o.class] || "unknown";
    ++tally[kind];
    const hit = (c.collision && c.collision.object === j) || (c.closest && c.closest.object === j);
    const p = polytope(o, COLOURS[kind], hit ? 0.85 : 0.65, 1, 3);
    p.userData = { index: j, truth: kind };
    (kind === "pseudo" ? groups.pseudo : groups.fused).add(p);
  });
  for (const k of c.known) groups.known.add(polytope(k, COLOURS.known, 0.25, 0.5, 2));
  c.zones.forEach((z, n) => {
    const hit = c.collision && c.collision.zone === n;
    const near = c.closest && c.closest.zone === n;
    groups.zones.add(polytope(z, hit ? COLOURS.zoneHit : COLOURS.zone, hit || near ? 0.3 : 0.035, hit || near ? 0.8 : 0.08, 1, 35));
  });
  if (c.closest_points) {
    const [a, b] = c.closest_points.map((p) => new THREE.Vector3(...p));
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints([a, b]),
      new THREE.LineBasicMaterial({ color: COLOURS.line, depthTest: false }));
    line.renderOrder = 4;  // drawn over everything: the pair is what the cycle's distance measures
    groups.closest.add(line);
    for (const p of [a, b]) {
      const dot = new THREE.Mesh(new THREE.SphereGeometry(0.015, 12, 8), new THREE.MeshBasicMaterial({ color: COLOURS.line }));
      dot.position.copy(p);
      groups.closest.add(dot);
    }
  }
  Object.assign(state, {
    index, frame: c.frame, time: c.time, fused: groups.fused.children.length + groups.pseudo.children.length,
    obstacles: tally.object, pseudo: tally.pseudo, robot: tally.robot, unknown: tally.unknown,
    known: groups.known.children.length, zones: groups.zones.children.length, sensors: groups.sensors.children.length,
    closest_line: groups.closest.children.length > 0,
  });
  describe(c);
  scrub.value = String(index);
  drawPlot();
  requestRender();
}

// ---- the side panel ------------------------------------------------------------------------------
const fmt = (x, digits = 3) => (x === null || x === undefined ? "none" : Number(x).toFixed(digits));
document.getElementById("source").textContent = run.source + " (" + cycles.length + " cycles)";

function describe(c) {
  document.getElementById("frameinfo").textContent = "frame " + c.frame + ", t = " + fmt(c.time, 2) + " s";
  const verdict = document.getElementById("verdict");
  verdict.className = c.safe ? "safe" : "unsafe";
  verdict.textContent = c.safe ? "safe" : "unsafe: " + c.reason_code;
  document.getElementById("reason").textContent = c.safe ? "" : c.reason || "";
  const rows = [
    ["min distance", c.min_distance === null ? "none near" : fmt(c.min_distance) + " m"],
    ["velocity scale", fmt(c.velocity_scale, 2)],
    ["fused objects", state.fused],
  ];
  if (run.truth) rows.push(["  with a true object", state.obstacles], ["  pseudo-objects", state.pseudo], ["  robot", state.robot]);
  rows.push(["known volumes", state.known], ["safety zones", state.zones]);
  if (c.closest) rows.push(["closest", "zone " + c.closest.zone + ", object " + c.closest.object]);
  if (c.collision) rows.push(["collision", "config " + c.collision.config + ", zone " + c.collision.zone + ", object " + c.collision.object]);
  const table = document.getElementById("numbers");
  table.replaceChildren(...rows.map(([k, v]) => {
    const tr = document.createElement("tr");
    for (const text of [k, v]) {
      const td = document.createElement("td");
      td.textContent = text;
      tr.appendChild(td);
    }
    return tr;
  }));
  document.getElementById("scrublabel").textContent = (current + 1) + " / " + cycles.length;
  document.title = "cellwatch view: frame " + c.frame;
  document.getElementById("state").textContent = JSON.stringify(state);
}

const layerBox = document.getElementById("layers");
for (const layer of LAYERS) {
  if (layer.truthOnly && !run.truth) continue;
  const label = document.createElement("label");
  const box = document.createElement("input");
  box.type = "checkbox";
  box.checked = true;
  box.addEventListener("change", () => { groups[layer.key].visible = box.checked; requestRender(); });
  const swatch = document.createElement("span");
  swatch.className = "swatch";
  swatch.style.background = "#" + layer.colour.toString(16).padStart(6, "0");
  label.append(box, swatch, layer.label);
  layerBox.appendChild(label);
}

// ---- timeline: play, scrub, and the minimum distance and velocity scale under it ---------------
const scrub = document.getElementById("scrub");
scrub.max = String(Math.max(0, cycles.length - 1));
scrub.addEventListener("input", () => show(Number(scrub.value)));
const playButton = document.getElementById("play");
let playing = false, lastStep = 0;
const period = cycles.length > 1 ? Math.max(1 / 60, (cycles[cycles.length - 1].time - cycles[0].time) / (cycles.length - 1)) : 0.1;
function setPlaying(on) {
  playing = on && cycles.length > 1;
  playButton.textContent = playing ? "Pause" : "Play";
  if (playing) {
    if (current >= cycles.length - 1) show(0);
    lastStep = performance.now();
    requestRender();
  }
}
playButton.addEventListener("click", () => setPlaying(!playing));

const plot = document.getElementById("plot");
const finite = cycles.map((c) => c.min_distance).filter((d) => d !== null);
const distanceTop = Math.max(0.1, ...finite) * 1.05;
function drawPlot() {
  const w = plot.clientWidth, h = plot.clientHeight, ratio = window.devicePixelRatio || 1;
  if (plot.width !== Math.round(w * ratio)) { plot.width = Math.round(w * ratio); plot.height = Math.round(h * ratio); }
  const g = plot.getContext("2d");
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.clearRect(0, 0, w, h);
  const left = 8, right = w - 8, n = cycles.length;
  const x = (i) => left + (n > 1 ? (i / (n - 1)) * (right - left) : (right - left) / 2);
  // Two strips: the minimum distance (above) and the velocity scale (below).
  const strips = [
    { top: 4, height: h / 2 - 10, label: "min distance (m), max " + distanceTop.toFixed(2), colour: "#2f6fdf",
      value: (c) => (c.min_distance === null ? null : c.min_distance / distanceTop) },
    { top: h / 2 + 4, height: h / 2 - 10, label: "velocity scale (0-1)", colour: "#1d8b3d", value: (c) => c.velocity_scale },
  ];
  for (const s of strips) {
    g.fillStyle = "#f6f7f9";
    g.fillRect(left, s.top, right - left, s.height);
    cycles.forEach((c, i) => {  // unsafe cycles: a red band
      if (!c.safe) {
        g.fillStyle = "#f7c9c9";
        g.fillRect(x(i) - Math.max(1, (right - left) / Math.max(n, 1) / 2), s.top, Math.max(2, (right - left) / Math.max(n, 1)), s.height);
      }
    });
    g.strokeStyle = s.colour;
    g.lineWidth = 1.5;
    g.beginPath();
    let pen = false;
    cycles.forEach((c, i) => {
      const v = s.value(c);
      if (v === null) { pen = false; return; }
      const y = s.top + s.height * (1 - Math.max(0, Math.min(1, v)));
      if (pen) g.lineTo(x(i), y); else g.moveTo(x(i), y);
      pen = true;
    });
    g.stroke();
    g.fillStyle = "#445";
    g.font = "11px system-ui, sans-serif";
    g.fillText(s.label, left + 4, s.top + 11);
  }
  if (current >= 0) {
    g.strokeStyle = "#111";
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(x(current), 0);
    g.lineTo(x(current), h);
    g.stroke();
  }
}
function scrubTo(event) {
  const r = plot.getBoundingClientRect();
  const f = (event.clientX - r.left - 8) / Math.max(1, r.width - 16);
  show(Math.round(f * (cycles.length - 1)));
}
plot.addEventListener("mousedown", (e) => { setPlaying(false); scrubTo(e); });
plot.addEventListener("mousemove", (e) => { if (e.buttons & 1) scrubTo(e); });

// ---- camera: orbit about a target (drag), pan (right or shift drag), zoom (wheel) --------------
const view = { target: new THREE.Vector3(), distance: 6, azimuth: -2.2, elevation: 0.6 };
function frameAll() {
  const b = bounds.clone();
  for (const c of cycles) for (const z of c.zones) for (let i = 0; i < z.v.length; i += 3)
    b.expandByPoint(new THREE.Vector3(z.v[i] / 1000, z.v[i + 1] / 1000, z.v[i + 2] / 1000));
  if (b.isEmpty()) b.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 2));
  b.getCenter(view.target);
  view.distance = b.getSize(new THREE.Vector3()).length() * 0.95;
}
function placeCamera() {
  const ce = Math.cos(view.elevation);
  camera.position.set(view.target.x + view.distance * ce * Math.cos(view.azimuth),
    view.target.y + view.distance * ce * Math.sin(view.azimuth), view.target.z + view.distance * Math.sin(view.elevation));
  camera.lookAt(view.target);
}
let drag = null;
host.addEventListener("contextmenu", (e) => e.preventDefault());
host.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey }; });
window.addEventListener("mouseup", () => { drag = null; });
window.addEventListener("mousemove", (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  drag.x = e.clientX;
  drag.y = e.clientY;
  if (drag.pan) {
    const scale = view.distance / Math.max(1, host.clientHeight);
    const rightDir = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
    const upDir = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
    view.target.addScaledVector(rightDir, -dx * scale).addScaledVector(upDir, dy * scale);
  } else {
    view.azimuth -= dx * 0.008;
    view.elevation = Math.max(-1.5, Math.min(1.5, view.elevation + dy * 0.008));
  }
  requestRender();
});
host.addEventListener("wheel", (e) => {
  e.preventDefault();
  view.distance *= Math.exp(e.deltaY * 0.001);
  requestRender();
}, { passive: false });
window.addEventListener("keydown", (e) => {
  if (e.key === " ") { setPlaying(!playing); e.preventDefault(); }
  if (e.key === "ArrowRight") { setPlaying(false); show(current + 1); }
  if (e.key === "ArrowLeft") { setPlaying(false); show(current - 1); }
});

// ---- drawing ---------------------------------------------------------------------------------------
let pending = false;
function requestRender() {
  if (!pending) { pending = true; requestAnimationFrame(frame); }
}
function frame(now) {
  pending = false;
  if (playing && now - lastStep >= period * 1000) {
    lastStep = now;
    if (current >= cycles.length - 1) setPlaying(false); else show(current + 1);
  }
  if (renderer) {
    const w = host.clientWidth, h = host.clientHeight;
    const size = renderer.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) { renderer.setSize(w, h, false); camera.aspect = w / Math.max(1, h); camera.updateProjectionMatrix(); }
    placeCamera();
    renderer.render(scene, camera);
  }
  if (playing) requestRender();
}
window.addEventListener("resize", () => { drawPlot(); requestRender(); });

// The start: #frame=N in the address shows the cycle of frame N (else the first); #play starts playing.
const hash = new URLSearchParams(location.hash.slice(1));
frameAll();
if (cycles.length === 0) {
  message.textContent = "the report holds no cycles";
  document.getElementById("state").textContent = JSON.stringify(state);
} else {
  const wanted = hash.has("frame") ? Number(hash.get("frame")) : cycles[0].frame;
  let index = cycles.findIndex((c) => c.frame >= wanted);
  show(index < 0 ? cycles.length - 1 : index);
  if (hash.has("play")) setPlaying(true);
}
placeCamera();
if (renderer) {
  renderer.setSize(host.clientWidth, host.clientHeight, false);
  camera.aspect = host.clientWidth / Math.max(1, host.clientHeight);
  camera.updateProjectionMatrix();
  placeCamera();
  renderer.render(scene, camera);  // draw once now, so a headless screenshot has the scene
}
state.ready = true;
document.getElementById("state").textContent = JSON.stringify(state);
