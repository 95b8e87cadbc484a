// Headless Chromium through playwright-core: Debian's chromium (or $CHROMIUM), WebGL on the
// software rasterizer, so that the viewer renders on a machine without a GPU; animation frames
// unthrottled (headless Chromium otherwise paces them at a rate of its own, often near 20 per
// second, which is not what a page gets on a display).
import fs from 'node:fs';
import { chromium } from 'playwright-core';

export async function launchChromium() {
  const executablePath = process.env.CHROMIUM || ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
  if (!executablePath) throw new Error('no Chromium found: apt-get install chromium, or set CHROMIUM to its path');
  return chromium.launch({
    executablePath,
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
           '--disable-gpu-vsync', '--disable-frame-rate-limit'],
  });
}
