// Opens a shared geardyn folder in headless chromium, waits for the recording to load to its
// known end, pauses at a set time, takes a screenshot and checks it: no crash, a recording
// active, the lightweight design's amber box drawn in the right half. Then it presses the page's
// layout buttons and checks that the views changed as each layout promises: the teacher's 3D
// views larger (more amber), the engineer's smaller, the standard one as at first. Every request
// stays on 127.0.0.1. Usage: node check.mjs URL END_S AT_S SCREENSHOT.png
import puppeteer from "puppeteer-core";

const [url, endS, atS, shot] = process.argv.slice(2);
const endNs = Math.floor(parseFloat(endS) * 1e9);
const atNs = Math.floor(parseFloat(atS) * 1e9);
const fail = (why) => {
  console.log(JSON.stringify({ ok: false, why }));
  process.exit(1);
};

const browser = await puppeteer.launch({
  executablePath: "/usr/bin/chromium",
  headless: "new",
  args: [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
    "--window-size=1600,1000",
  ],
  defaultViewport: { width: 1600, height: 1000 },
});
const t0 = Date.now();
try {
  const page = await browser.newPage();
  await page.emulateMediaFeatures([{ name: "prefers-color-scheme", value: "dark" }]);
  // Every request to another host is aborted here (the resolver rule would fail it too): the
  // viewer asks for fonts, analytics and example lists, none of which it needs.
  const blocked = [];
  await page.setRequestInterception(true);
  page.on("request", (r) => {
    const u = new URL(r.url());
    if (u.protocol.startsWith("http") && u.hostname !== "127.0.0.1") {
      blocked.push(u.hostname);
      r.abort();
    } else {
      r.continue();
    }
  });
  await page.goto(url, { waitUntil: "load", timeout: 60000 });
  const frame = await (await page.waitForSelector("iframe#viewer")).contentFrame();
  // Waits for the viewer (again after a layout button reloads it) to load the recording to its
  // end, pauses it at the set time and gives the rest of the data time to arrive.
  const settle = async () => {
    // The viewer's handle appears once its wasm has started.
    await frame.waitForFunction(() => window.geardyn_handle !== undefined, { timeout: 120000 });
    // Wait until the recording's sim_time reaches its known end.
    const deadline = Date.now() + 120000;
    let state;
    for (;;) {
      state = await frame.evaluate(() => {
        const h = window.geardyn_handle;
        if (!h) return { rec: null };
        if (h.has_panicked()) return { panicked: true, message: h.panic_message() };
        const rec = h.get_active_recording_id();
        if (!rec) return { rec: null };
        const range = h.get_timeline_time_range(rec, "sim_time");
        return { rec, max: range ? Number(range.max) : null };
      });
      if (state.panicked) fail(`the viewer crashed: ${state.message}`);
      if (state.rec && state.max !== null && state.max >= endNs) break;
      if (Date.now() > deadline) fail(`the recording did not load to its end: ${JSON.stringify(state)}`);
      await new Promise((r) => setTimeout(r, 1000));
    }
    await frame.evaluate(
      (at) => {
        const h = window.geardyn_handle;
        const rec = h.get_active_recording_id();
        h.set_playing(rec, false);
        h.set_time_for_timeline(rec, "sim_time", at);
      },
      atNs,
    );
    // The handle has no "all loaded" signal: the time range reaches its end with the first
    // design's data, the second's and the notes come after. Give the rest time to arrive.
    await new Promise((r) => setTimeout(r, 12000));
    if (await frame.evaluate(() => window.geardyn_handle.has_panicked())) {
      fail("the viewer crashed after seeking");
    }
    return state;
  };
  const state = await settle();
  const amber = async (file) => {
    await page.screenshot({ path: file });
    // Amber (the braided-composite box) in each half of the viewer.
    return await page.evaluate(async (src) => {
      const img = new Image();
      img.src = src;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      let left = 0, right = 0;
      for (let y = 0; y < c.height; y++) {
        for (let x = 0; x < c.width; x++) {
          const i = 4 * (y * c.width + x);
          const [r, gg, b] = [d[i], d[i + 1], d[i + 2]];
          if (r > 170 && gg > 95 && gg < 175 && b < 70 && r - gg > 40) {
            if (x < c.width / 2) left++; else right++;
          }
        }
      }
      return { left, right };
    }, "data:image/png;base64," + (await (await import("node:fs/promises")).readFile(file)).toString("base64"));
  };
  const counts = await amber(shot);
  // The layouts: each button opens its blueprint file into the running viewer.
  const layouts = {};
  for (const name of ["teacher", "engineer", "standard"]) {
    const button = await page.$(`nav button[data-layout="${name}"]`);
    if (!button) fail(`no ${name} layout button on the page`);
    // The button reloads the viewer with the recording and that layout's file.
    await button.click();
    await frame.waitForNavigation({ timeout: 60000 });
    await settle();
    layouts[name] = await amber(shot.replace(/\.png$/, `-${name}.png`));
  }
  const result = {
    ok:
      counts.right > 2000 && counts.right > 4 * counts.left &&
      layouts.teacher.right > 1.5 * counts.right &&
      layouts.engineer.right < 0.7 * counts.right &&
      Math.abs(layouts.standard.right - counts.right) < 0.2 * counts.right,
    seconds: (Date.now() - t0) / 1000,
    recording: state.rec,
    end_ns: state.max,
    amber_pixels: counts,
    layouts_amber_pixels: layouts,
    blocked_requests: [...new Set(blocked)],
  };
  console.log(JSON.stringify(result));
  process.exit(result.ok ? 0 : 1);
} finally {
  await browser.close();
}
