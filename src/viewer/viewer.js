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
  // Each glyph's matrix (column-major), as capability_glyphs places its shape: a cone opens
  // towards -axis from the centre, a cylinder both ways, a band spans the polar angles
  // pi/2 -+ a about the axis, a sphere is an octahedron of the glyph's radius. Also each glyph's
  // lowest x, y and z and the box of all (the camera frames it, the slider spans it).
  function placeGlyphs(glyphs, shapes) {
    const count = glyphs.count;
    const r = glyphs.radius;
    const matrices = new Float32Array(16 * count);
    const lowest = new Float64Array(3 * count);
    const boxLow = [Infinity, Infinity, Infinity];
    const boxHigh = [-Infinity, -Infinity, -Infinity];
    const axis = new THREE.Vector3();
    const u = new THREE.Vector3();
    const v = new THREE.Vector3();
    for (let g = 0; g < count; ++g) {
      const kind = glyphs.kinds[g];
      const a = glyphs.angles[g];
      let side = r;
      let along = r;
      if (kind === 1) {
        u.set(1, 0, 0);
        v.set(0, 1, 0);
        axis.set(0, 0, 1);
      } else {
        axis.fromArray(glyphs.axes, 3 * g).normalize();
        // Cones and cylinders open towards the reachable z-axes (-axis); a band is about it.
        if (kind !== 4) axis.negate();
        side = r * (kind === 4 ? Math.cos(a) : Math.sin(a));
        along = r * (kind === 4 ? Math.sin(a) : Math.cos(a));
        // The basis capability_glyphs builds around the axis.
        if (Math.abs(axis.x) < 0.9) u.set(1, 0, 0);
        else u.set(0, 1, 0);
        u.cross(axis).normalize();
        v.crossVectors(axis, u);
      }
      const o = 16 * g;
      matrices[o] = u.x * side;
      matrices[o + 1] = u.y * side;
      matrices[o + 2] = u.z * side;
      matrices[o + 4] = v.x * side;
      matrices[o + 5] = v.y * side;
      matrices[o + 6] = v.z * side;
      matrices[o + 8] = axis.x * along;
      matrices[o + 9] = axis.y * along;
      matrices[o + 10] = axis.z * along;
      matrices[o + 12] = glyphs.centres[3 * g];
      matrices[o + 13] = glyphs.centres[3 * g + 1];
      matrices[o + 14] = glyphs.centres[3 * g + 2];
      matrices[o + 15] = 1;
      const corners = shapes[kind].corners;
      for (let k = 0; k < 3; ++k) {
        let low = Infinity;
        let high = -Infinity;
        for (let i = 0; i < corners.length; i += 3) {
          const x = matrices[o + k] * corners[i] + matrices[o + 4 + k] * corners[i + 1] +
                    matrices[o + 8 + k] * corners[i + 2];
          low = Math.min(low, x);
          high = Math.max(high, x);
        }
        const centre = matrices[o + 12 + k];
        lowest[3 * g + k] = centre + low;
        boxLow[k] = Math.min(boxLow[k], centre + low);
        boxHigh[k] = Math.max(boxHigh[k], centre + high);
      }
    }
    glyphs.box.set(new THREE.Vector3().fromArray(boxLow), new THREE.Vector3().fromArray(boxHigh));
    Object.assign(glyphs, {shapes: shapes, matrices: matrices, lowest: lowest});
  }

  // The capability map's glyphs, one per non-empty voxel: kind, centre, axis, opening angle.
  let glyphs = null;
  if (data.capability) {
    const c = data.capability;
    glyphs = {count: c.count, radius: c.radius, segments: c.segments,
              kinds: new Uint8Array(buffer(c.kinds)), centres: float32(c.centres),
              axes: float32(c.axes), angles: float32(c.angles), box: new THREE.Box3()};
    if (glyphs.kinds.length !== c.count || glyphs.centres.length !== 3 * c.count ||
        glyphs.axes.length !== 3 * c.count || glyphs.angles.length !== c.count)
      throw new Error('the glyph arrays do not hold ' + c.count + ' glyphs');
    // Unit shapes, one vertex per face corner (flat faces). Rims at z = +-1 and radius 1, the
    // segments at the angles capability_glyphs uses: with the frame (u, v, w) of the glyph's
    // axis w scaled to (r sin a, r sin a, r cos a) a rim point is r (cos a w + sin a radial).
    const n = Math.max(c.segments, 3);
    const rim = (j, z) => [Math.cos(2 * Math.PI * j / n), Math.sin(2 * Math.PI * j / n), z];
    const unit = (name, triangles) => {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(triangles.flat(2)), 3));
      geometry.computeVertexNormals();
      geometry.computeBoundingSphere();
      const corners = new Set(triangles.flat().map((p) => p.join()));
      return {name: name, geometry: geometry,
              corners: Float32Array.from(Array.from(corners).join().split(','), Number)};
    };
    const fan = (z) => Array.from({length: n}, (_, j) => [[0, 0, 0], rim(j, z), rim(j + 1, z)]);
    const octahedron = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
    const shapes = {
      1: unit('sphere', [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5],
                         [3, 1, 5], [0, 3, 5]].map((f) => f.map((i) => octahedron[i]))),
      2: unit('cone', fan(1)),
      3: unit('cylinder', fan(1).concat(fan(-1))),
      4: unit('band', Array.from({length: n}, (_, j) => [
        [rim(j, 1), rim(j + 1, 1), rim(j + 1, -1)], [rim(j, 1), rim(j + 1, -1), rim(j, -1)]]).flat()),
    };
    placeGlyphs(glyphs, shapes);
  }
  if (bounds.isEmpty() && glyphs) bounds.copy(glyphs.box);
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
  // The arm in its IK configuration: each link's geometry (meshed once, in the link's frame)
  // placed at the grasp's frame of that link; an arm without geometry as a stick figure, a rod
  // between consecutive link origins.
  const armMaterial = new THREE.MeshLambertMaterial({color: 0x6d7484});
  const armLinks = data.arm_links.map((link) => ({name: link.name, pathIndex: link.path_index,
                                                  geometry: faceGeometry(link.mesh)}));
  function armModel(frames) {
    const group = new THREE.Group();
    for (const link of armLinks) {
      const mesh = new THREE.Mesh(link.geometry, armMaterial);
      const at = 16 * link.pathIndex;
      if (at + 16 > frames.length) throw new Error('arm link frame out of range');
      mesh.matrix.fromArray(frames.subarray(at, at + 16));
      mesh.matrixAutoUpdate = false;
      mesh.name = link.name;
      group.add(mesh);
    }
    return group;
  }
  function armFigure(frames) {
    const group = new THREE.Group();
    const rod = 0.012;
    const joint = new THREE.SphereGeometry(1.6 * rod, 16, 12);
    let previous = null;
    for (let at = 0; at + 16 <= frames.length; at += 16) {
      // The frame's origin: the translation column of the column-major 4 x 4.
      const p = new THREE.Vector3(frames[at + 12], frames[at + 13], frames[at + 14]);
      const ball = new THREE.Mesh(joint, armMaterial);
      ball.position.copy(p);
      ball.userData.joint = true;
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
    if (!g.arm_frames) shownArm = null;
    else if (armLinks.length) shownArm = armModel(float32(g.arm_frames));
    else shownArm = armFigure(float32(g.arm_frames));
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
  // cut by a plane perpendicular to one axis (glyphs at or below the slider stay). One
  // InstancedMesh per kind draws its unit shape once per glyph: the instance matrix maps the
  // unit shape onto capmap export's glyph (src/capability/glyph_export.cpp), the instanced
  // "color" attribute colours it. Each mesh keeps its glyphs sorted along the slice axis, so
  // the slice draws the first `count` of them (the plane clips the ones it crosses).
  let glyphView = null;
  if (glyphs) {
    const cut = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
    renderer.localClippingEnabled = true;
    const material = new THREE.MeshLambertMaterial({
      vertexColors: THREE.VertexColors, side: THREE.DoubleSide, clippingPlanes: [cut]});
    // Normals through the instance matrix's cofactor matrix (det times its inverse transpose):
    // three.js r111 uses the matrix itself, wrong for the glyphs' non-uniform scales.
    const instanced = 'transformedNormal = mat3( instanceMatrix ) * transformedNormal;';
    if (!THREE.ShaderChunk.defaultnormal_vertex.includes(instanced))
      throw new Error('three.js instancing normals: not the r111 shader chunk');
    const cofactor = THREE.ShaderChunk.defaultnormal_vertex.replace(instanced,
        'mat3 im = mat3( instanceMatrix );\n\ttransformedNormal = mat3( cross( im[1], im[2] ), ' +
        'cross( im[2], im[0] ), cross( im[0], im[1] ) ) * transformedNormal;');
    material.onBeforeCompile = (shader) => {
      shader.vertexShader = shader.vertexShader.replace('#include <defaultnormal_vertex>',
                                                        cofactor);
    };
    const sets = data.capability.colourings.map((c) => ({name: c.name, rgb: new Uint8Array(buffer(c.colours))}));
    if (sets.some((c) => c.rgb.length !== 3 * glyphs.count))
      throw new Error('a glyph colouring has not one colour per glyph');
    let colouring = 0;
    const meshes = [];
    for (const kind of [1, 2, 3, 4]) {
      const members = [];
      for (let g = 0; g < glyphs.count; ++g) if (glyphs.kinds[g] === kind) members.push(g);
      if (!members.length) continue;
      const geometry = glyphs.shapes[kind].geometry;
      geometry.setAttribute('color', new THREE.InstancedBufferAttribute(
          new Uint8Array(3 * members.length), 3, true));
      const mesh = new THREE.InstancedMesh(geometry, material, members.length);
      mesh.frustumCulled = false;  // its bounding sphere is the unit shape's, not the glyphs'
      meshes.push({kind: glyphs.shapes[kind].name, mesh: mesh, glyphs: members, keys: null});
      scene.add(mesh);
    }
    // Sorted by their lowest point along axis k, matrices (and colours) in that order.
    function sortAlong(k) {
      const low = glyphs.lowest;
      for (const entry of meshes) {
        entry.glyphs.sort((p, q) => low[3 * p + k] - low[3 * q + k] || p - q);
        entry.keys = Float64Array.from(entry.glyphs, (g) => low[3 * g + k]);
        const target = entry.mesh.instanceMatrix.array;
        const matrices = glyphs.matrices;
        for (let slot = 0; slot < entry.glyphs.length; ++slot)
          for (let i = 0, g = 16 * entry.glyphs[slot]; i < 16; ++i) target[16 * slot + i] = matrices[g + i];
        entry.mesh.instanceMatrix.needsUpdate = true;
      }
    }
    const legends = {shape: 'sphere green, cone orange, cylinder blue, band purple (capmap export)',
                     sfe: 'shape fit error: grey, light = 0, dark = 100',
                     index: 'reachability index: blue = 0 to red = 100'};
    const colouringSelect = document.getElementById('glyph-colouring');
    function colourGlyphs(k) {
      colouring = k;
      const rgb = sets[k].rgb;
      for (const entry of meshes) {
        const colours = entry.mesh.geometry.attributes.color;
        for (let slot = 0; slot < entry.glyphs.length; ++slot)
          for (let i = 0, g = 3 * entry.glyphs[slot]; i < 3; ++i) colours.array[3 * slot + i] = rgb[g + i];
        colours.needsUpdate = true;
      }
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
    let sortedAxis = -1;
    let at = 0;
    function slice() {
      const k = Number(axisSelect.value);
      if (k !== sortedAxis) {
        sortAlong(k);
        colourGlyphs(colouring);
        sortedAxis = k;
      }
      const names = ['x', 'y', 'z'];
      const low = glyphs.box.min.getComponent(k);
      const high = glyphs.box.max.getComponent(k);
      at = low + (high - low) * Number(slider.value) / 1000;
      const normal = new THREE.Vector3();
      normal.setComponent(k, -1);
      cut.set(normal, at + 1e-9);
      // Glyphs wholly above the plane are not drawn: the first `count` reach down to it.
      for (const entry of meshes) {
        let lo = 0;
        let hi = entry.keys.length;
        while (lo < hi) {
          const mid = (lo + hi) >> 1;
          if (entry.keys[mid] <= at + 1e-9) lo = mid + 1;
          else hi = mid;
        }
        entry.mesh.count = lo;
      }
      document.getElementById('slice-value').textContent = names[k] + ' \u2264 ' + at.toFixed(3) + ' m';
      render();
    }
    axisSelect.addEventListener('change', slice);
    slider.addEventListener('input', slice);
    // Start cut through the object's centre, so the glyphs around it do not hide it.
    if (object) {
      const low = glyphs.box.min.z;
      const high = glyphs.box.max.z;
      const start = Math.round(1000 * (sphere.center.z - low) / (high - low));
      slider.value = String(Math.min(Math.max(start, 0), 1000));
    }
    slice();
    document.getElementById('capability-box').hidden = false;
    // For the browser test: what is drawn, read back from the meshes' own buffers.
    glyphView = {
      count: glyphs.count,
      radius: glyphs.radius,
      at: () => at,
      colouring: () => sets[colouring].name,
      meshes: () => meshes.map((e) => ({kind: e.kind, instances: e.glyphs.length, drawn: e.mesh.count})),
      // Glyph g (its index in the data block): drawn or not, its instance colour and the world
      // positions of its unit shape's vertices under its instance matrix.
      glyph: (g) => {
        for (const e of meshes) {
          const slot = e.glyphs.indexOf(g);
          if (slot < 0) continue;
          const matrix = new THREE.Matrix4().fromArray(e.mesh.instanceMatrix.array, 16 * slot);
          const position = e.mesh.geometry.attributes.position;
          const points = [];
          for (let i = 0; i < position.count; ++i)
            points.push(new THREE.Vector3().fromBufferAttribute(position, i).applyMatrix4(matrix).toArray());
          return {kind: e.kind, drawn: slot < e.mesh.count,
                  colour: Array.from(e.mesh.geometry.attributes.color.array.subarray(3 * slot, 3 * slot + 3)),
                  points: points};
        }
        return null;
      },
    };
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
  if (glyphs) framedBox.union(glyphs.box);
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
    // The drawn arm's link meshes: name and world matrix (column-major), for the tests.
    armLinks: () => (shownArm ? shownArm.children.filter((c) => c.name).map((c) => {
      c.updateMatrixWorld(true);
      return {name: c.name, matrix: c.matrixWorld.toArray()};
    }) : []),
    // The stick figure's joints (the link origins it is drawn through), world coordinates.
    armJoints: () => (shownArm ? shownArm.children.filter((c) => c.userData.joint).map((c) => {
      c.updateMatrixWorld(true);
      return new THREE.Vector3().setFromMatrixPosition(c.matrixWorld).toArray();
    }) : []),
    showAttribute: showAttribute,
    attribute: () => (current >= 0 ? attributes[current].name : null),
    glyphs: glyphView,
  };
})();
