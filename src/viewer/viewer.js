// graspmap viewer: reads the JSON block #graspmap-data (written by src/viewer/viewer_page.cpp)
// and shows it with three.js r111 (THREE, THREE.OrbitControls inlined before this script).
(function () {
  'use strict';
  const scriptStart = performance.now();  // ms since navigation: the HTML and three.js parsed
  const data = JSON.parse(document.getElementById('graspmap-data').textContent);
  const parsed = performance.now();

  // Typed arrays travel as base64 of their little-endian bytes.
  function buffer(base64) {
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return bytes.buffer;
  }
  const float32 = (base64) => new Float32Array(buffer(base64));
  const uint32 = (base64) => new Uint32Array(buffer(base64));

  // One vertex per face corner (flat faces, one colour per face: faceIndex is the face).
  function faceGeometry(mesh) {
    const v = float32(mesh.vertices);
    const f = uint32(mesh.faces);
    const position = new Float32Array(3 * f.length);
    for (let i = 0; i < f.length; ++i) {
      const at = 3 * f[i];
      if (at + 2 >= v.length) throw new Error('face index out of range');
      position[3 * i] = v[at];
      position[3 * i + 1] = v[at + 1];
      position[3 * i + 2] = v[at + 2];
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(position, 3));
    geometry.computeVertexNormals();
    geometry.computeBoundingSphere();
    return geometry;
  }

  // Viridis, five stops (dark blue = low, yellow = high).
  const STOPS = [[0.267, 0.005, 0.329], [0.231, 0.322, 0.545], [0.129, 0.569, 0.549],
                 [0.369, 0.788, 0.384], [0.992, 0.906, 0.145]];
  function colour(t) {
    const x = Math.min(Math.max(t, 0), 1) * (STOPS.length - 1);
    const i = Math.min(Math.floor(x), STOPS.length - 2);
    const u = x - i;
    return STOPS[i].map((a, k) => a + u * (STOPS[i + 1][k] - a));
  }
  const format = (x) => (Math.abs(x) >= 1e4 || (x !== 0 && Math.abs(x) < 1e-3))
                            ? x.toExponential(3) : Number(x.toPrecision(4)).toString();

  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(view.clientWidth, view.clientHeight);
  renderer.setClearColor(0xf4f4f6);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, view.clientWidth / view.clientHeight, 1e-4, 100);
  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  const headlight = new THREE.DirectionalLight(0xffffff, 0.75);
  headlight.position.set(0.3, 0.6, 1);
  camera.add(headlight);
  scene.add(camera);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableKeys = false;  // the arrow keys step through the grasps
  controls.screenSpacePanning = true;
  // One frame at the end of the set-up, not one per step of it (a frame of a large capability
  // map costs seconds in software WebGL).
  let settingUp = true;
  const render = () => { if (!settingUp) renderer.render(scene, camera); };
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    camera.aspect = view.clientWidth / view.clientHeight;
    renderer.setSize(view.clientWidth, view.clientHeight);
    camera.updateProjectionMatrix();
    render();
  });
  document.getElementById('title').textContent = data.title;

  // The object and its grasps live in the object's frame; with an arm that frame sits at the
  // object's pose in the arm's base frame (the scene's), where the capability map and arm are.
  const objectFrame = new THREE.Group();
  if (data.object_in_base) {
    objectFrame.matrix.fromArray(data.object_in_base);
    objectFrame.matrixAutoUpdate = false;
  }
  scene.add(objectFrame);

  // The object, coloured by the chosen per-face attribute.
  let object = null;
  const attributes = data.attributes.map((a) => ({name: a.name, min: a.min, max: a.max,
                                                  values: float32(a.values)}));
  let current = -1;
  if (data.object) {
    const geometry = faceGeometry(data.object);
    const colours = new Float32Array(geometry.attributes.position.count * 3).fill(0.72);
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    object = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
      vertexColors: THREE.VertexColors, side: THREE.DoubleSide}));
    objectFrame.add(object);
  }
  function showAttribute(index) {
    const a = attributes[index];
    if (!a || !object) return;
    current = index;
    const colours = object.geometry.attributes.color;
    const span = a.max - a.min;
    for (let f = 0; f < a.values.length; ++f) {
      const value = a.values[f];
      const c = Number.isFinite(value) ? colour(span > 0 ? (value - a.min) / span : 0)
                                       : [0.6, 0.6, 0.6];
      for (let k = 0; k < 3; ++k) colours.setXYZ(3 * f + k, c[0], c[1], c[2]);
    }
    colours.needsUpdate = true;
    const bar = document.getElementById('legend-bar');
    const context = bar.getContext('2d');
    for (let x = 0; x < bar.width; ++x) {
      const c = colour(x / (bar.width - 1)).map((v) => Math.round(255 * v));
      context.fillStyle = 'rgb(' + c.join(',') + ')';
      context.fillRect(x, 0, 1, bar.height);
    }
    document.getElementById('legend-min').textContent = format(a.min);
    document.getElementById('legend-max').textContent = format(a.max);
    document.getElementById('attribute').value = String(index);
    render();
  }
  if (attributes.length) {
    const select = document.getElementById('attribute');
    attributes.forEach((a, i) => {
      const option = document.createElement('option');
      option.value = String(i);
      option.textContent = a.name;
      select.appendChild(option);
    });
    select.addEventListener('change', () => showAttribute(Number(select.value)));
    document.getElementById('attribute-box').hidden = false;
  }

  // The value under the cursor.
  const raycaster = new THREE.Raycaster();
  const hover = document.getElementById('hover');
  renderer.domElement.addEventListener('mousemove', (event) => {
    if (!object || current < 0) return;
    const box = renderer.domElement.getBoundingClientRect();
    const pointer = new THREE.Vector2(((event.clientX - box.left) / box.width) * 2 - 1,
                                      -((event.clientY - box.top) / box.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const hit = raycaster.intersectObject(object)[0];
    const a = attributes[current];
    hover.textContent = hit ? 'face ' + hit.faceIndex + ': ' + a.name + ' = ' +
                              format(a.values[hit.faceIndex]) : '\u00a0';
  });

  // Sizes of markers relative to the scene.
  scene.updateMatrixWorld(true);
  const bounds = new THREE.Box3();
  if (object) bounds.expandByObject(object);
  const grasps = data.grasps.map((g) => ({...g, points: float32(g.points),
                                          normals: float32(g.normals)}));
  if (bounds.isEmpty()) {
    for (const g of grasps)
      for (let i = 0; i < g.points.length; i += 3)
        bounds.expandByPoint(new THREE.Vector3(g.points[i], g.points[i + 1], g.points[i + 2])
                                 .applyMatrix4(objectFrame.matrixWorld));
  }
  let glyphs = null;
  if (bounds.isEmpty() && data.capability) {
    glyphs = faceGeometry(data.capability.mesh);
    bounds.copy(glyphs.boundingBox || new THREE.Box3().setFromBufferAttribute(glyphs.attributes.position));
  }
  if (bounds.isEmpty()) bounds.set(new THREE.Vector3(-0.05, -0.05, -0.05),
                                   new THREE.Vector3(0.05, 0.05, 0.05));
  const sphere = bounds.getBoundingSphere(new THREE.Sphere());
  const radius = Math.max(sphere.radius, 0.005);

  // The selected grasp: its hand, contacts, outward normals and friction cones.
  // The hand half see-through: the contacts, normals and cones inside its fingertips show.
  const handMaterial = new THREE.MeshLambertMaterial({color: 0xe07b39, side: THREE.DoubleSide,
                                                      transparent: true, opacity: 0.55});
  const contactMaterial = new THREE.MeshLambertMaterial({color: 0xd0202a});
  const coneMaterial = new THREE.MeshLambertMaterial({color: 0x2a62d0, transparent: true,
                                                      opacity: 0.35, side: THREE.DoubleSide,
                                                      depthWrite: false});
  const coneHeight = 0.2 * radius;
  const coneGeometry = new THREE.ConeGeometry(coneHeight * data.mu, coneHeight, 24, 1, true);
  coneGeometry.translate(0, -coneHeight / 2, 0);  // apex at the contact, opening along -y
  const contactGeometry = new THREE.SphereGeometry(0.025 * radius, 16, 12);
  let shown = null;
  let shownArm = null;
  let selected = -1;
  // The arm in its IK configuration as a stick figure: a rod between consecutive link origins.
  const armMaterial = new THREE.MeshLambertMaterial({color: 0x6d7484});
  function armFigure(points) {
    const group = new THREE.Group();
    const rod = 0.012;
    const joint = new THREE.SphereGeometry(1.6 * rod, 16, 12);
    let previous = null;
    for (let i = 0; i < points.length; i += 3) {
      const p = new THREE.Vector3(points[i], points[i + 1], points[i + 2]);
      const ball = new THREE.Mesh(joint, armMaterial);
      ball.position.copy(p);
      group.add(ball);
      if (previous && previous.distanceTo(p) > 1e-6) {
        const length = previous.distanceTo(p);
        const link = new THREE.Mesh(new THREE.CylinderGeometry(rod, rod, length, 16), armMaterial);
        link.position.copy(previous).add(p).multiplyScalar(0.5);
        link.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0),
                                           p.clone().sub(previous).normalize());
        group.add(link);
      }
      previous = p;
    }
    return group;
  }
  const list = document.getElementById('grasp-list');
  const info = document.getElementById('grasp-info');
  function select(index) {
    if (!grasps.length) return;
    index = Math.min(Math.max(index, 0), grasps.length - 1);
    if (shown) objectFrame.remove(shown);
    if (shownArm) scene.remove(shownArm);
    selected = index;
    const g = grasps[index];
    shown = new THREE.Group();
    if (!g.handMesh) g.handMesh = faceGeometry(g.hand);
    shown.add(new THREE.Mesh(g.handMesh, handMaterial));
    const up = new THREE.Vector3(0, -1, 0);
    for (let i = 0; i < g.points.length; i += 3) {
      const p = new THREE.Vector3(g.points[i], g.points[i + 1], g.points[i + 2]);
      const n = new THREE.Vector3(g.normals[i], g.normals[i + 1], g.normals[i + 2]).normalize();
      const dot = new THREE.Mesh(contactGeometry, contactMaterial);
      dot.position.copy(p);
      shown.add(dot);
      shown.add(new THREE.ArrowHelper(n, p, 0.3 * radius, 0x1a1a9a, 0.08 * radius,
                                      0.04 * radius));
      const cone = new THREE.Mesh(coneGeometry, coneMaterial);
      cone.position.copy(p);
      cone.quaternion.setFromUnitVectors(up, n);
      shown.add(cone);
    }
    objectFrame.add(shown);
    shownArm = g.arm ? armFigure(float32(g.arm)) : null;
    if (shownArm) scene.add(shownArm);
    for (const [k, item] of Array.from(list.children).entries())
      item.classList.toggle('selected', k === index);
    list.children[index].scrollIntoView({block: 'nearest'});
    info.innerHTML = '';
    const rows = [['quality', format(g.quality)], ['robust quality', format(g.robust_quality)],
                  ['attempt', String(g.attempt)], ['fingers', g.fingers.join(', ')],
                  ['max fingertip error', format(1000 * g.max_fingertip_error) + ' mm']];
    for (const [name, value] of rows) {
      const row = document.createElement('div');
      row.textContent = name + ': ' + value;
      info.appendChild(row);
    }
    render();
  }
  if (grasps.length) {
    grasps.forEach((g, i) => {
      const item = document.createElement('li');
      item.textContent = 'q ' + format(g.quality) + ' · robust ' + format(g.robust_quality) +
                         ' · attempt ' + g.attempt;
      item.addEventListener('click', () => select(i));
      list.appendChild(item);
    });
    document.getElementById('grasp-box').hidden = false;
    document.addEventListener('keydown', (event) => {
      if (event.target.tagName === 'SELECT') return;
      if (event.key === 'ArrowDown' || event.key === 'ArrowRight') select(selected + 1);
      else if (event.key === 'ArrowUp' || event.key === 'ArrowLeft') select(selected - 1);
      else return;
      event.preventDefault();
    });
  }

  // The capability map's glyphs (arm base frame), coloured by shape, SFE or reachability index,
  // cut by a plane perpendicular to one axis (glyphs at or below the slider stay).
  if (data.capability) {
    if (!glyphs) glyphs = faceGeometry(data.capability.mesh);
    if (!glyphs.boundingBox) glyphs.computeBoundingBox();
    const colours = new Float32Array(glyphs.attributes.position.count * 3);
    glyphs.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    const cut = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
    renderer.localClippingEnabled = true;
    const mesh = new THREE.Mesh(glyphs, new THREE.MeshLambertMaterial({
      vertexColors: THREE.VertexColors, side: THREE.DoubleSide, clippingPlanes: [cut]}));
    scene.add(mesh);
    const legends = {shape: 'sphere green, cone orange, cylinder blue, band purple (capmap export)',
                     sfe: 'shape fit error: grey, light = 0, dark = 100',
                     index: 'reachability index: blue = 0 to red = 100'};
    const colouringSelect = document.getElementById('glyph-colouring');
    const sets = data.capability.colourings.map((c) => ({name: c.name, rgb: new Uint8Array(buffer(c.colours))}));
    function colourGlyphs(k) {
      const rgb = sets[k].rgb;
      for (let f = 0; 3 * f < rgb.length; ++f)
        for (let corner = 0; corner < 3; ++corner)
          for (let k = 0; k < 3; ++k) colours[9 * f + 3 * corner + k] = rgb[3 * f + k] / 255;
      glyphs.attributes.color.needsUpdate = true;
      document.getElementById('glyph-legend').textContent = legends[sets[k].name] || sets[k].name;
      render();
    }
    sets.forEach((c, k) => {
      const option = document.createElement('option');
      option.value = String(k);
      option.textContent = c.name;
      colouringSelect.appendChild(option);
    });
    colouringSelect.addEventListener('change', () => colourGlyphs(Number(colouringSelect.value)));
    const axisSelect = document.getElementById('slice-axis');
    const slider = document.getElementById('slice');
    function slice() {
      const axis = Number(axisSelect.value);
      const names = ['x', 'y', 'z'];
      const low = glyphs.boundingBox.min.getComponent(axis);
      const high = glyphs.boundingBox.max.getComponent(axis);
      const at = low + (high - low) * Number(slider.value) / 1000;
      const normal = new THREE.Vector3();
      normal.setComponent(axis, -1);
      cut.set(normal, at + 1e-9);
      document.getElementById('slice-value').textContent = names[axis] + ' \u2264 ' + at.toFixed(3) + ' m';
      render();
    }
    axisSelect.addEventListener('change', slice);
    slider.addEventListener('input', slice);
    colourGlyphs(0);
    // Start cut through the object's centre, so the glyphs around it do not hide it.
    if (object) {
      const low = glyphs.boundingBox.min.z;
      const high = glyphs.boundingBox.max.z;
      const start = Math.round(1000 * (sphere.center.z - low) / (high - low));
      slider.value = String(Math.min(Math.max(start, 0), 1000));
    }
    slice();
    document.getElementById('capability-box').hidden = false;
  }

  // The planner funnel: candidates into and out of each stage.
  const funnel = data.stats && Array.isArray(data.stats.funnel) ? data.stats.funnel : [];
  if (funnel.length) {
    const box = document.getElementById('funnel');
    const top = Math.max(1, ...funnel.map((s) => s.in));
    for (const stage of funnel) {
      const row = document.createElement('div');
      row.className = 'bar-row';
      const label = document.createElement('div');
      label.className = 'bar-label';
      label.textContent = stage.stage;
      label.title = stage.stage;
      const bars = document.createElement('div');
      for (const [kind, value] of [['bar-in', stage.in], ['bar-out', stage.out]]) {
        const bar = document.createElement('div');
        bar.className = kind;
        bar.style.width = (100 * value / top).toFixed(2) + '%';
        bars.appendChild(bar);
      }
      const text = document.createElement('div');
      text.className = 'bar-text';
      text.textContent = stage.in + ' \u2192 ' + stage.out;
      bars.appendChild(text);
      row.append(label, bars);
      box.appendChild(row);
    }
    document.getElementById('funnel-box').hidden = false;
  }

  // The panel covers the left of the window: shift the picture's centre into the rest of it.
  function centreRightOfPanel() {
    const panel = document.getElementById('panel').getBoundingClientRect();
    const width = view.clientWidth;
    const height = view.clientHeight;
    const shift = panel.right < 0.6 * width ? panel.right / 2 : 0;
    camera.setViewOffset(width, height, -shift, 0, width, height);
    render();
  }
  window.addEventListener('resize', centreRightOfPanel);
  centreRightOfPanel();

  // Look at the object (or the contacts) from the front, slightly above.
  // With a capability map the view takes in the whole workspace (zoom in to the object).
  const framedBox = bounds.clone();
  if (glyphs) {
    if (!glyphs.boundingBox) glyphs.computeBoundingBox();
    framedBox.union(glyphs.boundingBox);
  }
  const framed = framedBox.getBoundingSphere(new THREE.Sphere());
  const framedRadius = Math.max(framed.radius, radius);
  controls.target.copy(framed.center);
  const distance = framedRadius / Math.sin(camera.fov * Math.PI / 360) * 1.15;
  camera.position.copy(framed.center).add(new THREE.Vector3(0.55, -0.75, 0.45)
                                             .normalize().multiplyScalar(distance));
  camera.up.set(0, 0, 1);
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  controls.update();
  if (attributes.length) showAttribute(data.attribute);
  if (grasps.length) select(0);
  const built = performance.now();
  settingUp = false;
  render();
  window.graspmapViewer = {
    ready: true,
    // ms since navigation: this script started (page and three.js parsed), ..., last frame drawn.
    // Between them: the JSON parsed, the meshes built (and drawn as selections changed).
    timings: {script_start: scriptStart, parsed: parsed, built: built, ready: performance.now()},
    grasps: grasps.length,
    select: select,
    selected: () => selected,
    armShown: () => shownArm !== null,
    showAttribute: showAttribute,
    attribute: () => (current >= 0 ? attributes[current].name : null),
  };
})();
