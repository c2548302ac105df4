// Shared set-up of the end-to-end tests: Debian's Chromium driven by playwright-core (never a
// downloaded browser; see ../shared/TOOLCHAIN.md), and the page served by build.sh.
import { chromium } from 'playwright-core';

export const BASE_URL = process.env.AEROPROP_URL ?? 'http://127.0.0.1:8080/';

export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

/** Opens the page and collects console errors and uncaught exceptions into `errors`. */
export async function openPage(browser, url = BASE_URL) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  page.on('pageerror', (err) => errors.push(String(err)));
  await page.goto(url);
  return { page, errors };
}
