// node hmi_browser.mjs HTTP_URL SHOT_DIR
//
// Drives the web HMI served by a running bolter-bridge in Debian's Chromium, headless, through
// puppeteer-core, as two operator stations "hmi-a" and "hmi-b" (two pages):
//   live     20 snapshots of what A's six joint panels show (text, tick and value of position,
//            reference, setpoint, tracking error, controller mode, valve), each after the shown
//            tick of joint 1 moved on;
//   refused  A takes command (its "Take command" button, the planner's AuthorityState names it
//            the holder); B clicks the pose "drill" and shows the planner's rejection;
//   pose     A clicks "drill": its goal status goes to completed; then A's panels once their
//            ticks are 2000 past the completion;
//   drill    the drill bit's pose A shows; A's "Drill at" 50 mm below it: the goal's end, and
//            the bit A shows 2000 ticks later;
//   plan     the bolting plan A offers; hole 1 positioned ("Position") and drilled ("Drill");
//   jog      A holds "1 +" down for a while, then lets go (the stop goal);
//   deadman  a second page of A holds "1 +" and is closed while it does (no stop goal);
//   estop    B (no authority) presses EMERGENCY STOP: A shows every joint's emergency_stop bit.
// Screenshots of both pages into SHOT_DIR (hmi-a.png, hmi-b.png). Prints one JSON object with
// what the pages showed; the caller compares it with the system's recording. Every wait is on a
// condition of the page, with generous timeouts (a loaded host): no fixed sleeps.
import { mkdirSync } from "node:fs";

import { goalBox, launchBrowser, openPage, panels, shownTick, toolShown, waitGoal, waitTickPast,
  WAIT } from "./hmi_page.mjs";

const [base, shotDir] = process.argv.slice(2);
const out = { station: {}, live: [], refused: null, pose: null, drill: null, jog: null,
              deadman: null, estop: null };
mkdirSync(shotDir, { recursive: true });

const browser = await launchBrowser();
const stage = (name) => {
  out.stage = name;
  console.error(`hmi_browser: ${(performance.now() / 1000).toFixed(1)} s: ${name}`);
};
const fail = async (why) => {
  console.error(`hmi_browser: ${JSON.stringify(out).slice(0, 1500)}`);
  console.error(`hmi_browser: failed at stage '${out.stage}': ${why}`);
  await browser.close().catch(() => {});
  process.exit(1);
};
async function open(station) {
  const page = await openPage(browser, `${base}/?station=${station}`, station);
  out.station[station] = await page.evaluate(() => window.bolterHmi.station);
  return page;
}

try {
  stage("open A");
  const a = await open("hmi-a");
  stage("live");
  // live: 20 snapshots, each after joint 1's shown tick moved on.
  for (let k = 0; k < 20; k++) {
    const t = await shownTick(a);
    await waitTickPast(a, t);
    out.live.push(await panels(a));
  }

  stage("refused");
  // refused: A in command, B's goal rejected with the planner's reason.
  await a.click("#authority-request");
  await a.waitForFunction(() => document.getElementById("authority").dataset.holder === "hmi-a", WAIT);
  const b = await open("hmi-b");
  await b.bringToFront();
  await b.click('button[data-pose="drill"]');
  out.refused = await waitGoal(b, ["rejected"]);
  await b.screenshot({ path: `${shotDir}/hmi-b.png` });

  stage("pose");
  // pose: A's drill goal completes; then its panels 2000 ticks later.
  // A page in the background draws no frames, and puppeteer's click waits for one: the page
  // acted on comes to the front first.
  await a.bringToFront();
  await a.click('button[data-pose="drill"]');
  const done = await waitGoal(a, ["completed", "rejected", "stopped"]);
  await waitTickPast(a, Number(done.tick) + 2000);
  out.pose = { goal: done, panels: await panels(a) };

  stage("drill");
  // drill: the bit's pose as shown (bolter/tool_state), then "Drill at" 50 mm below it with the
  // feed as it is (the inputs filled by "Current", z edited): the goal's end, and the bit shown
  // once its tick is 2000 past that.
  const tool = () => toolShown(a);
  await a.waitForFunction(() => document.getElementById("tool").dataset.tick, WAIT);
  const shownTool = await tool();
  await a.click("#drill-copy");
  const z = Number(await a.$eval("#drill-z", (e) => e.value));
  await a.$eval("#drill-z", (e, v) => { e.value = v; }, (z - 0.05).toFixed(3));
  const target = await a.evaluate(() => ["x", "y", "z", "dx", "dy", "dz"].map((n) =>
    Number(document.getElementById(`drill-${n}`).value)));
  const previous = (await goalBox(a)).id;  // the pose's goal, completed: wait for the new one
  await a.click("#drill-at");
  const drilled = await (await a.waitForFunction((prev, ss) => {
    const b = document.getElementById("goal-status");
    return b.dataset.goalId !== prev && ss.includes(b.dataset.state) &&
      { id: b.dataset.goalId, state: b.dataset.state, reason: b.dataset.reason ?? "",
        tick: b.dataset.tick ?? null, text: b.textContent };
  }, WAIT, previous, ["completed", "rejected", "stopped"])).jsonValue();
  await a.waitForFunction((tt) => Number(document.getElementById("tool").dataset.tick) > tt,
    WAIT, Number(drilled.tick) + 2000);
  out.drill = { shown: shownTool, target, goal: drilled, after: await tool() };

  stage("plan");
  // plan: the bolting plan the bridge offers (its plans directory), hole 1 positioned at its
  // standoff ("Position": the plan runner's drill-at), then drilled ("Drill": approach, retract).
  await a.waitForFunction(() => !document.getElementById("plan-row").hidden, WAIT);
  const offered = await a.evaluate(() => ({
    file: document.getElementById("plan-select").selectedOptions[0]?.textContent,
    holes: [...document.querySelectorAll("#holes button")].map((b) => b.dataset.hole),
  }));
  const planBox = (phases) => a.waitForFunction((ps) => {
    const d = document.getElementById("plan-status").dataset;
    return (ps.includes(d.phase) || /rejected|stopped/.test(d.message)) &&
      { ...d, text: document.getElementById("plan-status").textContent };
  }, WAIT, phases).then((h) => h.jsonValue());
  await a.click("#plan-position");
  const positioned = await planBox(["positioned"]);
  let holeDrilled = null;
  if (positioned.phase === "positioned") {
    await a.click("#plan-drill");
    holeDrilled = await a.waitForFunction(() => {
      const d = document.getElementById("plan-status").dataset;
      return (d.done.split(",").includes("1") || /rejected|stopped/.test(d.message)) && { ...d };
    }, WAIT).then((h) => h.jsonValue());
  }
  out.plan = { offered, positioned, drilled: holeDrilled,
               ids: await a.evaluate(() => ({ ...window.bolterHmi.plan.ids })) };

  stage("jog");
  // jog: "1 +" held until the shown setpoint of joint 1 has risen 20 mm, then let go.
  const before = await panels(a);
  const jog = await a.$("#jog-1-plus");
  const box = await jog.boundingBox();
  await a.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await a.mouse.down();
  const jogGoal = await waitGoal(a, ["active", "accepted", "rejected"]);
  if (jogGoal.state !== "rejected") {
    await a.waitForFunction((s0) =>
      Number(document.querySelector("#j1 [data-field=setpoint]").dataset.value) > s0 + 0.02,
    WAIT, Number(before[1].setpoint.value));
  }
  await a.mouse.up();
  await a.waitForFunction((id) => {
    const b = document.getElementById("goal-status");
    return b.dataset.goalId !== id && ["completed", "rejected", "stopped"].includes(b.dataset.state);
  }, WAIT, jogGoal.id);
  const stop = await goalBox(a);
  // Stopped: the shown setpoint of joint 1 unchanged over 500 ticks.
  const t0 = await shownTick(a);
  await waitTickPast(a, t0 + 200);
  const p0 = await panels(a);
  await waitTickPast(a, t0 + 700);
  out.jog = { before: before[1], goal: jogGoal, stop, after: (await panels(a))[1], settled: p0[1] };

  stage("deadman");
  // deadman: a second page of station A holds "1 +" for 0.8 s of plant time (four renewals of
  // the HMI's jog) and is closed with the button still down: no release, no stop goal. A then
  // shows the panels 2000 ticks later; the caller finds in the recording that the renewals
  // continued the jog and that the joint came to rest by itself.
  const a2 = await open("hmi-a");
  await a2.bringToFront();
  const held = await a2.$("#jog-1-plus");
  const hb = await held.boundingBox();
  await a2.mouse.move(hb.x + hb.width / 2, hb.y + hb.height / 2);
  await a2.mouse.down();
  const pressed = await shownTick(a2);
  await waitTickPast(a2, pressed + 800);
  const closed = await shownTick(a2);
  await a2.close();
  await a.bringToFront();
  await waitTickPast(a, closed + 2000);
  out.deadman = { pressed, closed, after: (await panels(a))[1] };

  stage("estop");
  // estop: from B, which has no authority.
  await b.bringToFront();
  await b.click("#estop");
  await a.bringToFront();
  await a.waitForFunction(() => [1, 2, 3, 4, 5, 6].every((j) =>
    document.querySelector(`#j${j} .flags`).textContent.includes("emergency_stop")), WAIT);
  await a.waitForFunction(() => document.getElementById("estop-state").dataset.engaged === "true", WAIT);
  out.estop = { panels: await panels(a), badge: await a.$eval("#estop-state", (e) => e.textContent),
                faults: await a.$eval("#faults", (e) => e.textContent) };
  await a.screenshot({ path: `${shotDir}/hmi-a.png` });
} catch (e) {
  await fail(e.stack || e);
}
await browser.close();
process.stdout.write(JSON.stringify(out) + "\n", () => process.exit(0));
