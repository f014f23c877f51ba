// The viewer page in a real browser: Debian's chromium, headless, driven by puppeteer-core.
//   node viewer_test.mjs GRASPMAP_CLI WORK_DIR
// Plans grasps and builds a small grasp map of the mug with the CLI, writes the viewer page and
// checks in Chromium: no console error, the canvas is not blank, the grasp list holds the
// file's grasps by quality, stepping changes the picture, the legend shows the attribute's
// range (as `map info` reports it), the funnel has one bar per stage; then the plot pages of
// bench table1 | sweep --plot and capmap export --plot load without error, draw every plot and
// show the value under the cursor. With GRASPMAP_SCREENSHOT_DIR set it also saves the
// screenshots (docs/viewer-*.png, docs/plot-*.png).
// Exit 77 (ctest: skipped) only when Chromium or puppeteer-core is missing outside CI.
import {execFileSync} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {createRequire} from 'node:module';

const [cli, work] = process.argv.slice(2);
if (!cli || !work) {
  console.error('usage: node viewer_test.mjs GRASPMAP_CLI WORK_DIR');
  process.exit(2);
}
function skip(why) {
  if (process.env.CI) {
    console.error(`browser test: ${why} (CI is set: this is a failure, not a skip)`);
    process.exit(1);
  }
  console.error(`browser test skipped: ${why} (./graspmap.sh deps installs it)`);
  process.exit(77);
}
const chromium = process.env.GRASPMAP_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromium)) skip(`no Chromium at ${chromium}`);
let puppeteer;
try {
  puppeteer = createRequire(import.meta.url)('puppeteer-core');
} catch {
  skip('puppeteer-core is not installed in tests/browser/node_modules (npm ci)');
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
}
const run = (args) => execFileSync(cli, args, {encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe']});

fs.rmSync(work, {recursive: true, force: true});
fs.mkdirSync(work, {recursive: true});
const file = (name) => path.join(work, name);
run(['plan', '--object', 'mug', '--count', '4', '--seed', '3', '--out', file('grasps.jsonl'),
     '--stats', file('stats.json')]);
run(['map', 'build', '--object', 'mug', '--sampler', 'hand', '--grasps', '6', '--seed', '3', '--out', file('map.h5')]);
const info = JSON.parse(run(['map', 'info', file('map.h5')]));
run(['view', '--object', 'mug', '--grasps', file('grasps.jsonl'), '--map', file('map.h5'),
     '--stats', file('stats.json'), '--out', file('mug.html')]);
const planned = fs.readFileSync(file('grasps.jsonl'), 'utf8').trim().split('\n').map(JSON.parse);
const stats = JSON.parse(fs.readFileSync(file('stats.json'), 'utf8'));
// The page's number format (viewer.js `format`).
const fmt = (x) => (Math.abs(x) >= 1e4 || (x !== 0 && Math.abs(x) < 1e-3))
                       ? x.toExponential(3) : Number(x.toPrecision(4)).toString();
// The page's own data block, decoded here (Node's base64, not the page's atob path).
const dataOf = (name) => {
  const html = fs.readFileSync(file(name), 'utf8');
  const opening = '<script type="application/json" id="graspmap-data">';
  const block = html.slice(html.indexOf(opening) + opening.length);
  return JSON.parse(block.slice(0, block.indexOf('</script>')));
};
const data = dataOf('mug.html');
const float32 = (b64) => {
  const bytes = Buffer.from(b64, 'base64');
  return new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
};

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--window-size=1000,700'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({width: 1000, height: 700});
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push('request failed: ' + r.url()));
  const started = Date.now();
  await page.goto('file://' + file('mug.html'), {waitUntil: 'load'});
  await page.waitForFunction(() => window.graspmapViewer && window.graspmapViewer.ready,
                             {timeout: 20000});
  console.log(`page ready in ${Date.now() - started} ms`);

  // Pixels of the WebGL canvas right of the panel, read back in the page.
  const pixels = () => page.evaluate(() => {
    const source = document.querySelector('#view canvas');
    const canvas = document.createElement('canvas');
    canvas.width = source.width;
    canvas.height = source.height;
    const context = canvas.getContext('2d');
    context.drawImage(source, 0, 0);
    return Array.from(context.getImageData(0, 0, canvas.width, canvas.height).data);
  });
  const background = [0xf4, 0xf4, 0xf6];
  const notBackground = (p) => {
    let n = 0;
    for (let i = 0; i < p.length; i += 4)
      if (Math.abs(p[i] - background[0]) + Math.abs(p[i + 1] - background[1]) +
          Math.abs(p[i + 2] - background[2]) > 30) ++n;
    return n / (p.length / 4);
  };
  const changed = (a, b) => {
    let n = 0;
    for (let i = 0; i < a.length; i += 4)
      if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 30) ++n;
    return n / (a.length / 4);
  };
  const shots = process.env.GRASPMAP_SCREENSHOT_DIR;
  if (shots) await page.screenshot({path: path.join(shots, 'viewer-mug.png')});

  const first = await pixels();
  const covered = notBackground(first);
  check(covered > 0.05 && covered < 0.95, `canvas not blank: ${(100 * covered).toFixed(1)}% of pixels differ from the background`);

  const items = await page.$$eval('#grasp-list li', (li) => li.map((x) => x.textContent));
  check(items.length === planned.length, `grasp list has ${items.length} entries, the file ${planned.length}`);
  const byQuality = planned.slice().sort((a, b) => b.quality - a.quality || a.attempt - b.attempt);
  check(items.every((text, i) => text.includes('attempt ' + byQuality[i].attempt)),
        'grasp list in order of quality, highest first');
  const infoText = await page.$eval('#grasp-info', (e) => e.textContent);
  check(infoText.includes('quality: ' + fmt(byQuality[0].quality)) &&
        infoText.includes('robust quality: ' + fmt(byQuality[0].robust_quality)),
        'the selected grasp shows its quality and robust quality');

  await page.keyboard.press('ArrowDown');
  const second = await pixels();
  check(await page.evaluate(() => window.graspmapViewer.selected()) === 1, 'ArrowDown selects the second grasp');
  const moved = changed(first, second);
  check(moved > 0.002, `stepping to the next grasp changes ${(100 * moved).toFixed(2)}% of the pixels`);
  await page.click('#grasp-list li:nth-child(3)');
  check(await page.evaluate(() => window.graspmapViewer.selected()) === 2, 'a click selects its grasp');
  if (shots) await page.screenshot({path: path.join(shots, 'viewer-mug-grasp3.png')});

  const legend = async () => [await page.$eval('#legend-min', (e) => e.textContent),
                              await page.$eval('#legend-max', (e) => e.textContent)];
  const [low, high] = await legend();
  check(high === String(info.max_face_frequency), `legend of frequency ends at ${high} (map info: ${info.max_face_frequency})`);
  check(low === '0', `legend of frequency starts at ${low} (faces in no grasp)`);
  const names = await page.$$eval('#attribute option', (o) => o.map((x) => x.textContent));
  check(names.join() === 'frequency,mean,max,min,probability', `attributes selectable: ${names.join()}`);
  await page.select('#attribute', '2');
  const [, maxHigh] = await legend();
  check(maxHigh === fmt(info.max_quality), `legend of max quality ends at ${maxHigh} (map info: ${info.max_quality})`);
  const third = await pixels();
  check(changed(second, third) > 0.002, 'another attribute recolours the object');

  // The value under the cursor: scan the canvas right of the panel until a face is hit.
  const maxValues = float32(data.attributes.find((a) => a.name === 'max').values);
  let hover = '';
  for (let y = 150; y < 650 && !hover.startsWith('face'); y += 50)
    for (let x = 400; x < 950 && !hover.startsWith('face'); x += 50) {
      await page.mouse.move(x, y);
      hover = await page.$eval('#hover', (e) => e.textContent);
    }
  const hit = /^face (\d+): max = (\S+)$/.exec(hover);
  check(hit !== null && hit[2] === fmt(maxValues[Number(hit[1])]),
        `value under the cursor: "${hover}" (the data block: ${hit ? fmt(maxValues[Number(hit[1])]) : '-'})`);

  const bars = await page.$$eval('#funnel .bar-row', (rows) => rows.length);
  check(bars === stats.funnel.length, `funnel chart: ${bars} bars for ${stats.funnel.length} stages`);
  check(errors.length === 0, 'no console error' + (errors.length ? ': ' + errors.join(' | ') : ''));

  // The object in an arm's workspace: capability-map glyphs, slicing, the arm's IK posture.
  const pose = ['--object-pose', '0.6', '0', '0.4', '0', '0', '0', '1'];
  run(['capmap', 'build', '--voxel', '0.1', '--points', '30', '--rolls', '2', '--out', file('arm.h5')]);
  run(['plan', '--object', 'mug', '--arm', 'default', '--capmap', file('arm.h5'), ...pose,
       '--count', '3', '--seed', '1', '--out', file('reach.jsonl')]);
  run(['view', '--capmap', file('arm.h5'), '--object', 'mug', ...pose, '--grasps',
       file('reach.jsonl'), '--out', file('reach.html')]);
  const reach = await browser.newPage();
  await reach.setViewport({width: 1000, height: 700});
  reach.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  reach.on('pageerror', (e) => errors.push(String(e)));
  await reach.goto('file://' + file('reach.html'), {waitUntil: 'load'});
  await reach.waitForFunction(() => window.graspmapViewer && window.graspmapViewer.ready,
                              {timeout: 20000});
  const colourings = await reach.$$eval('#glyph-colouring option', (o) => o.map((x) => x.textContent));
  check(colourings.join() === 'shape,sfe,index', `glyph colourings: ${colourings.join()}`);
  check(await reach.evaluate(() => window.graspmapViewer.armShown()), 'the selected grasp shows the arm');
  // The glyphs: one instance per voxel with a shape (as `capmap info` counts them), each placed
  // and coloured as the page's data block says, read back from the instanced meshes' buffers.
  const armInfo = JSON.parse(run(['capmap', 'info', file('arm.h5')]));
  const reachData = dataOf('reach.html');
  const capability = reachData.capability;
  // The arm: each link's mesh of the data block, placed at the selected grasp's frame of it.
  const drawnLinks = await reach.evaluate(() => window.graspmapViewer.armLinks());
  const selectedFrames = float32(reachData.grasps[0].arm_frames);
  const misplaced = drawnLinks.filter((link, i) => {
    const at = 16 * reachData.arm_links[i].path_index;
    return link.name !== reachData.arm_links[i].name ||
           link.matrix.some((x, k) => Math.abs(x - selectedFrames[at + k]) > 1e-6);
  });
  check(reachData.arm_links.length === 8 && drawnLinks.length === reachData.arm_links.length &&
        misplaced.length === 0,
        `the arm's ${drawnLinks.length} link meshes (the data block: ${reachData.arm_links.length}) at the grasp's link frames` +
        (misplaced.length ? `; misplaced: ${misplaced.map((l) => l.name).join(', ')}` : ''));
  const kinds = Buffer.from(capability.kinds, 'base64');
  const centres = float32(capability.centres);
  const axes = float32(capability.axes);
  const angles = float32(capability.angles);
  const colourSet = (name) => Buffer.from(capability.colourings.find((c) => c.name === name).colours, 'base64');
  const glyphMeshes = await reach.evaluate(() => window.graspmapViewer.glyphs.meshes());
  const kindNames = ['empty', 'sphere', 'cone', 'cylinder', 'band'];
  const instances = (name) => (glyphMeshes.find((m) => m.kind === name) || {instances: 0}).instances;
  check(capability.count === armInfo.nonempty_voxels && kinds.length === capability.count,
        `the page has ${capability.count} glyphs, the map ${armInfo.nonempty_voxels} non-empty voxels`);
  check(kindNames.slice(1).every((name) => instances(name) === armInfo.shapes[name]) &&
        glyphMeshes.every((m) => m.instances > 0),
        `one instanced mesh per shape, instances per shape as capmap info counts them: ${JSON.stringify(glyphMeshes)} (capmap info: ${JSON.stringify(armInfo.shapes)})`);
  const shapeRgb = {sphere: [40, 170, 60], cone: [220, 120, 30], cylinder: [40, 110, 220], band: [170, 50, 190]};
  // The first glyph of each shape: its instance colour, and its vertices where capmap export
  // puts them (within the glyph radius of the voxel centre; rim points at the opening angle).
  const firstOf = kindNames.slice(1).map((name) => kinds.indexOf(kindNames.indexOf(name))).filter((g) => g >= 0);
  const glyphAt = (g) => reach.evaluate((g) => window.graspmapViewer.glyphs.glyph(g), g);
  const placed = async (colouring) => {
    const rgb = colourSet(colouring);
    const wrong = [];
    for (const g of firstOf) {
      const glyph = await glyphAt(g);
      const name = kindNames[kinds[g]];
      const want = Array.from(rgb.subarray(3 * g, 3 * g + 3));
      if (glyph.kind !== name || glyph.colour.join() !== want.join() ||
          (colouring === 'shape' && want.join() !== shapeRgb[name].join()))
        wrong.push(`glyph ${g} (${name}): ${glyph.kind} coloured ${glyph.colour} (data ${want})`);
      const r = capability.radius;
      const a = angles[g];
      const axis = [axes[3 * g], axes[3 * g + 1], axes[3 * g + 2]];
      for (const p of glyph.points) {
        const d = p.map((x, k) => x - centres[3 * g + k]);
        const length = Math.hypot(...d);
        if (length < 1e-6 * r && (name === 'cone' || name === 'cylinder')) continue;  // apex
        const along = d.reduce((t, x, k) => t + x * axis[k], 0);
        const across = Math.hypot(d[1] * axis[2] - d[2] * axis[1], d[2] * axis[0] - d[0] * axis[2],
                                  d[0] * axis[1] - d[1] * axis[0]);
        const polar = Math.atan2(across, along);
        const expected = name === 'cone' ? [Math.PI - a] : name === 'cylinder' ? [a, Math.PI - a]
                         : name === 'band' ? [Math.PI / 2 - a, Math.PI / 2 + a] : [polar];
        if (Math.abs(length - r) > 1e-5 * r || !expected.some((e) => Math.abs(polar - e) < 1e-4)) {
          wrong.push(`glyph ${g} (${name}): a vertex at ${length.toFixed(5)} m, ${polar.toFixed(4)} rad from the axis`);
          break;
        }
      }
    }
    return wrong;
  };
  let wrong = await placed('shape');
  check(firstOf.length > 0 && wrong.length === 0,
        `glyphs ${firstOf.join(', ')} (one per shape) placed and coloured by shape as the data block says` + (wrong.length ? ': ' + wrong.join('; ') : ''));
  // Every glyph drawn or not as the slice says: drawn exactly when its lowest vertex is at or
  // below the plane (the page draws the first `count` instances of each mesh).
  const sliceAgrees = () => reach.evaluate(() => {
    const view = window.graspmapViewer.glyphs;
    const axis = Number(document.getElementById('slice-axis').value);
    let drawn = 0;
    let disagree = 0;
    for (let g = 0; g < view.count; ++g) {
      const glyph = view.glyph(g);
      const low = Math.min(...glyph.points.map((p) => p[axis]));
      if (glyph.drawn) ++drawn;
      if (glyph.drawn !== (low <= view.at() + 1e-9)) ++disagree;
    }
    const counted = view.meshes().reduce((t, m) => t + m.drawn, 0);
    return {drawn, disagree, counted, count: view.count};
  });
  const setSlice = (tab, value) => tab.$eval('#slice', (e, v) => { e.value = v; e.dispatchEvent(new Event('input')); }, value);
  const startValue = await reach.$eval('#slice', (e) => e.value);
  const starting = await sliceAgrees();
  check(starting.disagree === 0 && starting.counted === starting.drawn && starting.drawn > 0 && starting.drawn < starting.count,
        `the starting slice draws ${starting.drawn} of ${starting.count} glyphs, each exactly when it reaches down to the plane (${starting.disagree} disagree)`);
  await reach.select('#slice-axis', '0');
  await setSlice(reach, '400');
  const acrossX = await sliceAgrees();
  check(acrossX.disagree === 0 && acrossX.drawn > 0 && acrossX.drawn < acrossX.count,
        `the slice across x at 0.4 draws ${acrossX.drawn} of ${acrossX.count} glyphs (${acrossX.disagree} disagree)`);
  await setSlice(reach, '0');
  const bottom = await sliceAgrees();
  check(bottom.disagree === 0 && bottom.drawn < acrossX.drawn,
        `the slice at the lowest x draws ${bottom.drawn} glyphs (${bottom.disagree} disagree)`);
  await reach.select('#slice-axis', '2');
  await setSlice(reach, startValue);
  const pixelsOf = (tab) => tab.evaluate(() => {
    const source = document.querySelector('#view canvas');
    const canvas = document.createElement('canvas');
    canvas.width = source.width;
    canvas.height = source.height;
    const context = canvas.getContext('2d');
    context.drawImage(source, 0, 0);
    return Array.from(context.getImageData(0, 0, canvas.width, canvas.height).data);
  });
  const byShape = await pixelsOf(reach);
  await reach.select('#glyph-colouring', '2');
  wrong = await placed('index');
  check(wrong.length === 0 && await reach.evaluate(() => window.graspmapViewer.glyphs.colouring()) === 'index',
        'the index colouring recolours the instances as the data block says' + (wrong.length ? ': ' + wrong.join('; ') : ''));
  if (shots) await reach.screenshot({path: path.join(shots, 'viewer-reach.png')});
  const whole = await pixelsOf(reach);
  check(changed(byShape, whole) > 0.01, `colouring by index instead of shape changes ${(100 * changed(byShape, whole)).toFixed(1)}% of the pixels`);
  check(notBackground(whole) > 0.05, `workspace not blank: ${(100 * notBackground(whole)).toFixed(1)}%`);
  await setSlice(reach, '1000');
  const sliced = await pixelsOf(reach);
  check(changed(whole, sliced) > 0.01, `moving the slice plane to the top changes ${(100 * changed(whole, sliced)).toFixed(1)}% of the pixels`);
  const top = await sliceAgrees();
  check(top.drawn === top.count && top.counted === top.count, `the slice at the top draws all ${top.count} glyphs (${top.drawn})`);
  // With the slice below every glyph the object, the hand and the arm are what is left.
  await setSlice(reach, '0');
  const bare = await sliceAgrees();
  const armScene = await pixelsOf(reach);
  check(bare.drawn < starting.drawn && notBackground(armScene) > 0.002,
        `the slice at the bottom draws ${bare.drawn} glyphs (the bottom layer), and with the arm, hand and object they fill ${(100 * notBackground(armScene)).toFixed(1)}% of the view`);
  if (shots) await reach.screenshot({path: path.join(shots, 'viewer-reach-arm.png')});
  check(errors.length === 0, 'no console error on the workspace page' + (errors.length ? ': ' + errors.join(' | ') : ''));

  // An arm without link geometry (the shipped iiwa's URDF with its shapes taken out): the
  // selected grasp's arm as a stick figure, a joint at each of its link frames' origins.
  const bareArm = fs.readFileSync(new URL('../../data/arms/iiwa14.urdf', import.meta.url), 'utf8')
                      .replace(/<(visual|collision)>[\s\S]*?<\/\1>/g, '');
  fs.writeFileSync(file('bare_arm.urdf'), bareArm);
  run(['view', '--object', 'mug', ...pose, '--arm', file('bare_arm.urdf'), '--base', 'base_link',
       '--tip', 'flange', '--grasps', file('reach.jsonl'), '--out', file('stick.html')]);
  const stick = await browser.newPage();
  await stick.setViewport({width: 1000, height: 700});
  const stickErrors = [];
  stick.on('console', (m) => { if (m.type() === 'error') stickErrors.push(m.text()); });
  stick.on('pageerror', (e) => stickErrors.push(String(e)));
  await stick.goto('file://' + file('stick.html'), {waitUntil: 'load'});
  await stick.waitForFunction(() => window.graspmapViewer && window.graspmapViewer.ready,
                              {timeout: 20000});
  const stickData = dataOf('stick.html');
  const origins = float32(stickData.grasps[0].arm_frames);
  const joints = await stick.evaluate(() => window.graspmapViewer.armJoints());
  const stickMeshes = await stick.evaluate(() => window.graspmapViewer.armLinks());
  const offOrigin = joints.filter((p, i) => p.some((x, k) => Math.abs(x - origins[16 * i + 12 + k]) > 1e-6));
  check(stickData.arm_links.length === 0 && stickMeshes.length === 0 &&
        await stick.evaluate(() => window.graspmapViewer.armShown()) &&
        joints.length === origins.length / 16 && joints.length > 2 && offOrigin.length === 0,
        `an arm without link geometry: a stick figure of ${joints.length} joints at the grasp's ${origins.length / 16} link origins, ${stickMeshes.length} link meshes`);
  check(stickErrors.length === 0, 'no console error on the stick-figure page' + (stickErrors.length ? ': ' + stickErrors.join(' | ') : ''));

  // The plot pages (bench --plot, capmap export --plot): small runs on the map above.
  const small = ['--map-grasps', '5', '--grasps', '2', '--cache-dir', file('cache')];
  run(['bench', 'table1', '--objects', 'sphere', 'banana', ...small, '--plot', file('table1.html')]);
  run(['bench', 'sweep', '--object', 'sphere', '--positions', '3', '--orientations', '3',
       '--capmap', file('arm.h5'), ...small, '--plot', file('sweep.html')]);
  run(['capmap', 'export', file('arm.h5'), '--what', 'index', '--plot', file('index.html')]);
  for (const [name, figures] of [['table1', 3], ['sweep', 2], ['index', 1]]) {
    const plot = await browser.newPage();
    await plot.setViewport({width: 1000, height: 900});
    const plotErrors = [];
    plot.on('console', (m) => { if (m.type() === 'error') plotErrors.push(m.text()); });
    plot.on('pageerror', (e) => plotErrors.push(String(e)));
    plot.on('requestfailed', (r) => plotErrors.push('request failed: ' + r.url()));
    await plot.goto('file://' + file(name + '.html'), {waitUntil: 'load'});
    await plot.waitForFunction(() => window.graspmapPlot && window.graspmapPlot.ready, {timeout: 20000});
    check(await plot.evaluate(() => window.graspmapPlot.figures) === figures, `${name}: ${figures} plots`);
    // Each plot drawn alone on a canvas (with the page's shared gradient and hatch): how many of
    // its pixels are not the white background, and how many colours it has.
    const drawn = await plot.evaluate(async () => {
      const defs = document.querySelector('svg defs');
      const stats = [];
      for (const svg of document.querySelectorAll('svg.plot')) {
        const copy = svg.cloneNode(true);
        copy.insertBefore(defs.cloneNode(true), copy.firstChild);
        const image = new Image();
        image.src = 'data:image/svg+xml;charset=utf-8,' + encodeURIComponent(new XMLSerializer().serializeToString(copy));
        await image.decode();
        const canvas = document.createElement('canvas');
        canvas.width = image.width;
        canvas.height = image.height;
        const context = canvas.getContext('2d');
        context.fillStyle = '#fff';
        context.fillRect(0, 0, canvas.width, canvas.height);
        context.drawImage(image, 0, 0);
        const p = context.getImageData(0, 0, canvas.width, canvas.height).data;
        let ink = 0;
        const colours = new Set();
        for (let i = 0; i < p.length; i += 4) {
          if (p[i] + p[i + 1] + p[i + 2] < 3 * 245) ++ink;
          colours.add((p[i] >> 4) * 256 + (p[i + 1] >> 4) * 16 + (p[i + 2] >> 4));
        }
        stats.push({ink: ink / (p.length / 4), colours: colours.size});
      }
      return stats;
    });
    check(drawn.length === figures && drawn.every((d) => d.ink > 0.03 && d.ink < 0.97 && d.colours > 4),
          `${name}: every plot drawn (${drawn.map((d) => (100 * d.ink).toFixed(1) + '% ink, ' + d.colours + ' colours').join('; ')})`);
    // The value under the cursor: the first drawn value's sentence, shown when pointed at.
    const target = await plot.$('[data-hover]');
    const expected = await target.evaluate((e) => e.getAttribute('data-hover'));
    await target.hover();
    const shown = await plot.$eval('#hover', (e) => e.textContent);
    check(shown === expected && shown.length > 0, `${name}: pointing shows "${shown}"`);
    if (shots) await plot.screenshot({path: path.join(shots, `plot-${name}.png`), fullPage: true});
    check(plotErrors.length === 0, `${name}: no console error` + (plotErrors.length ? ': ' + plotErrors.join(' | ') : ''));
  }
} finally {
  await browser.close();
}
if (failures) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log('browser test passed');
