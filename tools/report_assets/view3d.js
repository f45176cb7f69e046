// The interactive 3D view of `thermo report` (scenarios/src/report_view3d.cpp
// writes its data). Bundled with three.js into one classic script at build
// time (scenarios/CMakeLists.txt) and inlined into index.html.
//
// Every element <figure class="view3d"> holds a <script type="application/json">
// payload (report_view3d.h: View3dPayload) and a <canvas>. Per view: the
// thermal cloud as points in the report's false colour, the detected walls as
// translucent quads with outlines, the true windows as dashed outlines (true
// state's colour), the detected windows as solid outlines over translucent
// quads (predicted label's colour); orbit controls; a click on a detected
// window shows its recorded posteriors in the figure's .v3-info element.
//
// After the first frame each canvas gets data-drawn-pixels (pixels that differ
// from the background, read back from the drawing buffer), and <body> gets
// data-views (views found) and data-views-drawn (views with drawn pixels): the
// headless-browser test (tests/scenarios/check_report_page.sh) reads them.
// Opened as index.html#pick-test, the page also clicks the centre of every
// view's first detected window and sets body data-picks (views with a
// detected window) and data-picks-shown (clicks that showed a window's
// posteriors), the test of the click path.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const kBackground = 0x000000;

function Bytes(base64) {
  const text = atob(base64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return bytes;
}

function V(p) {
  return new THREE.Vector3(p[0], p[1], p[2]);
}

function Points(cloud) {
  const q = new Uint16Array(Bytes(cloud.positions_u16).buffer);
  const index = Bytes(cloud.colour_index);
  const palette = Bytes(cloud.palette_rgb);
  const n = cloud.count;
  const position = new Float32Array(3 * n);
  const colour = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    for (let a = 0; a < 3; ++a) {
      position[3 * i + a] = cloud.origin[a] + cloud.step[a] * q[3 * i + a];
      colour[3 * i + a] = palette[3 * index[i] + a] / 255;
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(position, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colour, 3));
  const material = new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors: true });
  return new THREE.Points(geometry, material);
}

// Window outlines and fills are drawn over the points (no depth test, as in
// the static view), so a window is never hidden by the points on its glass.
function Outline(corners, colour, dashed, onTop) {
  const geometry = new THREE.BufferGeometry().setFromPoints(corners.map(V));
  const options = { color: colour, depthTest: !onTop };
  const material = dashed
    ? new THREE.LineDashedMaterial({ ...options, dashSize: 0.1, gapSize: 0.07 })
    : new THREE.LineBasicMaterial(options);
  const line = new THREE.LineLoop(geometry, material);
  if (dashed) line.computeLineDistances();
  line.renderOrder = onTop ? 3 : 1;
  return line;
}

function Quad(corners, colour, opacity, onTop) {
  const c = corners.map(V);
  const geometry = new THREE.BufferGeometry().setFromPoints([c[0], c[1], c[2], c[0], c[2], c[3]]);
  const material = new THREE.MeshBasicMaterial({
    color: colour,
    transparent: true,
    opacity: opacity,
    side: THREE.DoubleSide,
    depthWrite: false,
    depthTest: !onTop,
  });
  const mesh = new THREE.Mesh(geometry, material);
  mesh.renderOrder = onTop ? 2 : 1;
  return mesh;
}

function Cell(text) {
  const td = document.createElement('td');
  td.textContent = text;
  return td;
}

// The clicked detected window's recorded posteriors, label, P(error) and truth.
function ShowWindow(info, w) {
  info.textContent = '';
  const title = document.createElement('b');
  title.textContent = 'detected window ' + (w.index + 1) + ': ' + w.label +
    (w.labeled ? '' : ' (unlabelled: too few coloured samples)');
  info.appendChild(title);
  const table = document.createElement('table');
  const rows = [
    ['P(closed)', w.posterior[0].toFixed(4)],
    ['P(open)', w.posterior[1].toFixed(4)],
    ['P(damaged)', w.posterior[2].toFixed(4)],
    ['P(error) = 1 − max', w.p_error.toFixed(4)],
    ['true window', w.truth ? w.truth.id + ' (' + w.truth.state + ')' : 'none (false detection)'],
  ];
  for (const [key, value] of rows) {
    const tr = document.createElement('tr');
    tr.appendChild(Cell(key));
    tr.appendChild(Cell(value));
    table.appendChild(tr);
  }
  info.appendChild(table);
  info.setAttribute('data-shown', String(w.index));
}

function Layer(figure, name, object) {
  const box = figure.querySelector('input[data-layer="' + name + '"]');
  if (box) box.addEventListener('change', () => { object.visible = box.checked; });
}

// Pixels of the drawing buffer that differ from the (black) background.
function DrawnPixels(renderer) {
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const pixels = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let drawn = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    if (pixels[i] || pixels[i + 1] || pixels[i + 2]) ++drawn;
  }
  return drawn;
}

function Scene(data) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(kBackground);
  const layers = { points: Points(data.cloud), walls: new THREE.Group(),
    true: new THREE.Group(), detected: new THREE.Group() };
  for (const wall of data.walls) {
    layers.walls.add(Quad(wall.corners, wall.colour, 0.08, false));
    layers.walls.add(Outline(wall.corners, wall.colour, false, false));
  }
  for (const w of data.true_windows) layers.true.add(Outline(w.corners, w.colour, true, true));
  const pickable = [];
  for (const w of data.detected_windows) {
    const quad = Quad(w.corners, w.colour, 0.35, true);
    quad.userData.window = w;
    pickable.push(quad);
    layers.detected.add(quad);
    layers.detected.add(Outline(w.corners, w.colour, false, true));
  }
  for (const layer of Object.values(layers)) scene.add(layer);
  return { scene, layers, pickable };
}

function View(figure) {
  const data = JSON.parse(figure.querySelector('script[type="application/json"]').textContent);
  const canvas = figure.querySelector('canvas');
  const info = figure.querySelector('.v3-info');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
  renderer.setSize(canvas.width, canvas.height, false);
  const { scene, layers, pickable } = Scene(data);
  const camera = new THREE.PerspectiveCamera(50, canvas.width / canvas.height, 0.05, 200);
  camera.up.set(0, 0, 1);
  camera.position.copy(V(data.camera.eye));
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(V(data.camera.target));
  controls.update();
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);
  for (const name of Object.keys(layers)) {
    Layer(figure, name, layers[name]);
    const box = figure.querySelector('input[data-layer="' + name + '"]');
    if (box) box.addEventListener('change', render);
  }
  // A click (pointer released within 4 px of where it went down) picks a window.
  const raycaster = new THREE.Raycaster();
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const r = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1,
      -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hits = raycaster.intersectObjects(pickable.filter(() => layers.detected.visible));
    if (hits.length) ShowWindow(info, hits[0].object.userData.window);
  });
  render();
  const drawn = DrawnPixels(renderer);
  canvas.setAttribute('data-drawn-pixels', String(drawn));
  const click = () => {
    if (!pickable.length) return null;
    const centre = new THREE.Vector3();
    for (const p of data.detected_windows[0].corners) centre.add(V(p).multiplyScalar(0.25));
    centre.project(camera);
    const r = canvas.getBoundingClientRect();
    const at = { clientX: r.left + ((centre.x + 1) / 2) * r.width,
      clientY: r.top + ((1 - centre.y) / 2) * r.height, bubbles: true, pointerId: 1 };
    canvas.dispatchEvent(new PointerEvent('pointerdown', at));
    canvas.dispatchEvent(new PointerEvent('pointerup', at));
    return info.hasAttribute('data-shown') && info.textContent.includes('P(damaged)');
  };
  return { drawn: drawn > 0, click };
}

function Start() {
  const figures = document.querySelectorAll('figure.view3d');
  const views = Array.from(figures, View);
  document.body.setAttribute('data-views', String(figures.length));
  document.body.setAttribute('data-views-drawn', String(views.filter((v) => v.drawn).length));
  if (location.hash !== '#pick-test') return;
  const clicks = views.map((v) => v.click()).filter((shown) => shown !== null);
  document.body.setAttribute('data-picks', String(clicks.length));
  document.body.setAttribute('data-picks-shown', String(clicks.filter((s) => s).length));
}

if (document.readyState === 'loading') {
  document.addEventListener('DOMContentLoaded', Start);
} else {
  Start();
}
