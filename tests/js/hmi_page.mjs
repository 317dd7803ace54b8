// What the browser tests of the web HMI share: Debian's Chromium, headless, through
// puppeteer-core; a page opened and waited for until it is connected with publish rights and
// every joint panel shows every stream; and readers of what the page shows (its elements' data
// attributes: the value and the tick it was shown for). Every wait is on a condition of the
// page, with generous timeouts (a loaded host): no fixed sleeps.
import puppeteer from "puppeteer-core";

export const WAIT = { timeout: 120000, polling: 100 };

export function launchBrowser() {
  return puppeteer.launch({
    executablePath: process.env.BOLTER_CHROMIUM || "/usr/bin/chromium",
    headless: true,
    // --no-sandbox: the test runs as root, where Chromium's sandbox refuses to start.
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
           "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
           "--disable-backgrounding-occluded-windows"],
    protocolTimeout: 240000,
  });
}

// A 1280x800 page at `url`, once connected with publish rights and every joint panel showing
// every stream: the joint state, the reference and setpoint, the controller status (error,
// mode; published less often than the states, so on a slow machine it comes last) and the
// valve command.
export async function openPage(browser, url, label) {
  const page = await browser.newPage();
  page.setDefaultTimeout(WAIT.timeout);
  page.on("pageerror", (e) => console.error(`[${label}] page error: ${e}`));
  page.on("console", (m) => { if (m.type() === "error") console.error(`[${label}] ${m.text()}`); });
  await page.setViewport({ width: 1280, height: 800 });
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => {
    const conn = document.getElementById("conn")?.textContent;
    const shown = [1, 2, 3, 4, 5, 6].every((j) =>
      ["position", "reference", "setpoint", "error", "valve"].every((f) =>
        document.querySelector(`#j${j} [data-field=${f}]`)?.dataset.tick));
    return conn === "connected" && shown;
  }, WAIT);
  return page;
}

// What the six panels show now.
export const panels = (page) => page.evaluate(() => {
  const joints = {};
  for (let j = 1; j <= 6; j++) {
    const f = {};
    for (const d of document.querySelectorAll(`#j${j} [data-field]`))
      f[d.dataset.field] = { text: d.textContent, tick: d.dataset.tick ?? null, value: d.dataset.value ?? null };
    f.flags = document.querySelector(`#j${j} .flags`).textContent;
    joints[j] = f;
  }
  return joints;
});
export const goalBox = (page) => page.evaluate(() => {
  const b = document.getElementById("goal-status");
  return { id: b.dataset.goalId, state: b.dataset.state, reason: b.dataset.reason ?? "",
           tick: b.dataset.tick ?? null, text: b.textContent };
});
export const shownTick = (page, j = 1) => page.evaluate((jj) =>
  Number(document.querySelector(`#j${jj} [data-field=position]`).dataset.tick), j);
export const waitTickPast = (page, t) => page.waitForFunction((tt) =>
  Number(document.querySelector("#j1 [data-field=position]").dataset.tick) > tt, WAIT, t);
// Waits until the goal box shows one of `states` and returns what it shows then, read in the
// same evaluation: a held jog's renewal (every 0.2 s) replaces the box's goal with a newer one
// that is only "sent", so a second read could see that one instead.
export const waitGoal = async (page, states) => (await page.waitForFunction((ss) => {
  const b = document.getElementById("goal-status");
  return ss.includes(b.dataset.state) &&
    { id: b.dataset.goalId, state: b.dataset.state, reason: b.dataset.reason ?? "",
      tick: b.dataset.tick ?? null, text: b.textContent };
}, WAIT, states)).jsonValue();
// The drill bit's pose the page shows (bolter/tool_state): its tick, [x y z dx dy dz], text.
export const toolShown = (page) => page.evaluate(() => {
  const t = document.getElementById("tool");
  return { tick: t.dataset.tick, value: t.dataset.value, text: t.textContent };
});
