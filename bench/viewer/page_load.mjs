// How long a viewer page takes to load in headless Chromium (docs/BENCHMARKS.md, "viewer page"):
//   node bench/viewer/page_load.mjs PAGE.html [RUNS]
// Prints the page size and per run: `wall`, ms from the call to navigate until the page's ready
// flag is seen (includes opening the tab); `script_start`, ms from the navigation's start until
// the viewer's script starts (HTML and three.js parsed); `parsed`, its JSON block parsed;
// `built`, the meshes built and coloured (frames drawn on the way included); `ready`, the last
// frame's render() returned (its draws queued: the browser may still be drawing them); `drawn`,
// a one-pixel read of the canvas done after the ready flag was seen (every draw finished; an
// upper bound of the time to the first picture, by the flag's polling). Uses the
// browser test's puppeteer-core (tests/browser/node_modules) and /usr/bin/chromium with
// SwiftShader (software WebGL: a laptop's GPU draws faster).
import fs from 'node:fs';
import path from 'node:path';
import {createRequire} from 'node:module';
import {fileURLToPath} from 'node:url';

const [page, runs = '3'] = process.argv.slice(2);
const here = path.dirname(fileURLToPath(import.meta.url));
const puppeteer = createRequire(path.join(here, '../../tests/browser/package.json'))('puppeteer-core');
const browser = await puppeteer.launch({
  executablePath: process.env.GRASPMAP_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const size = fs.statSync(page).size;
const times = [];
try {
  for (let i = 0; i < Number(runs); ++i) {
    const tab = await browser.newPage();
    await tab.setViewport({width: 1280, height: 800});
    const start = Date.now();
    await tab.goto('file://' + path.resolve(page));
    await tab.waitForFunction(() => window.graspmapViewer && window.graspmapViewer.ready,
                              {timeout: 60000});
    const inPage = await tab.evaluate(() => {
      // render() returns when the draws are queued: a one-pixel read waits until they are done.
      const gl = document.querySelector('#view canvas').getContext('webgl');
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      return {...window.graspmapViewer.timings, drawn: performance.now()};
    });
    const ms = (x) => Math.round(x);
    times.push({wall: Date.now() - start, script_start: ms(inPage.script_start),
                parsed: ms(inPage.parsed), built: ms(inPage.built), ready: ms(inPage.ready),
                drawn: ms(inPage.drawn)});
    await tab.close();
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify({page, bytes: size, load_ms: times}));
