// Headless-Chromium driver of scripts/cesium-test.sh (playwright-core, pinned in package.json):
// opens czml-check.html?cases=... from the local server, waits for window.czmlResult, prints the
// page's log, saves the Viewer canvas the page rendered (if WebGL worked) as a PNG, and exits 1 on any failure or
// load error (a page error or console error counts as one).
//
// Usage: node run-browser.cjs URL SCREENSHOT.png CHROMIUM
"use strict";
const fs = require("fs");
const { chromium } = require("playwright-core");

const t0 = Date.now();
const stamp = (what) => console.log(`  [driver ${((Date.now() - t0) / 1000).toFixed(1)} s] ${what}`);

async function main() {
  const [url, screenshot, executablePath] = process.argv.slice(2);
  const browser = await chromium.launch({
    executablePath,
    headless: true,
    timeout: 30000,
    // Software WebGL (SwiftShader through ANGLE): there is no GPU. --no-sandbox: the test runs as
    // root in CI, where Chromium's sandbox refuses to start.
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
           "--ignore-gpu-blocklist"],
  });
  stamp("chromium started");
  const errors = [];
  try {
    const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
    page.on("pageerror", (e) => errors.push("page error: " + e.message));
    page.on("console", (m) => {
      if (m.type() === "error") errors.push("console error: " + m.text());
    });
    page.on("requestfailed", (r) => errors.push("request failed: " + r.url()));
    await page.goto(url, { timeout: 30000 });
    try {
      await page.waitForFunction(() => window.czmlResult !== undefined, null, { timeout: 90000 });
    } catch (e) {
      const log = await page.evaluate(() => window.czmlLog || []);
      for (const line of log) console.log("  " + line);
      throw e;
    }
    const result = await page.evaluate(() => window.czmlResult);
    stamp("page done");
    for (const line of result.log) console.log("  " + line);
    if (result.rendered) {
      // The Viewer's canvas as the page read it back (page.screenshot waits for frames that
      // SwiftShader draws slowly).
      fs.writeFileSync(screenshot, Buffer.from(result.png.replace(/^data:image\/png;base64,/, ""), "base64"));
      console.log(`  screenshot: ${screenshot}`);
    }
    const failures = result.failures.concat(errors);
    console.log(`WEBGL=${result.webgl ? 1 : 0} RENDERED=${result.rendered ? 1 : 0}`);
    if (failures.length) {
      for (const f of failures) console.error("FAIL: " + f);
      return 1;
    }
    return 0;
  } finally {
    await browser.close();
    stamp("chromium closed");
  }
}

main().then((code) => process.exit(code), (e) => {
  console.error("FAIL: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
