// node hmi_boom.mjs HTTP_URL ARM SHOT_DIR
//
// The web HMI of a two-boom machine (a bolter-bridge with --arms) in Debian's Chromium, headless,
// as station "hmi-ARM" on the page of boom ARM (?arm=ARM): the boom buttons show ARM as the
// page's; the page takes command of that boom ("Take command": the boom's planner names it the
// holder; asked again once the boom is free if another station held it) and sends the pose "drill" (its goal status goes to completed); 2000 ticks later, what
// the six joint panels and the drill bit's row show. A screenshot into SHOT_DIR/hmi-ARM.png.
// Prints one JSON object: {arm, booms, active, authority, goal, panels, tool}; the caller
// compares it with the recording.
import { mkdirSync } from "node:fs";

import { launchBrowser, openPage, panels, toolShown, waitGoal, waitTickPast, WAIT }
  from "./hmi_page.mjs";

const [base, arm, shotDir] = process.argv.slice(2);
const station = `hmi-${arm}`;
mkdirSync(shotDir, { recursive: true });
const browser = await launchBrowser();
const out = {};
try {
  const page = await openPage(browser, `${base}/?station=${station}&arm=${arm}`, station);
  out.arm = await page.evaluate(() => window.bolterHmi.arm());
  out.booms = await page.$$eval("#booms button", (bs) => bs.map((b) => b.dataset.arm));
  out.active = await page.$$eval("#booms button.active", (bs) => bs.map((b) => b.dataset.arm));
  // Command of the boom: a station that sent a goal while nobody held it holds it until its
  // keep-alives stop (the planner's timeout); refused meanwhile, the page asks again once the
  // boom is free, as an operator would.
  for (let attempt = 0; attempt < 5; attempt++) {
    await page.click("#authority-request");
    const seen = await (await page.waitForFunction((s) => {
      const d = document.getElementById("authority").dataset;
      return (d.holder === s || d.decision === "refused") && { ...d };
    }, WAIT, station)).jsonValue();
    if (seen.holder === station) break;
    out.refusedWhileHeldBy = seen.holder;
    await page.waitForFunction(() => document.getElementById("authority").dataset.holder === "",
      WAIT);
  }
  out.authority = await page.$eval("#authority", (e) => e.dataset.holder);
  await page.click('button[data-pose="drill"]');
  out.goal = await waitGoal(page, ["completed", "rejected", "stopped"]);
  await waitTickPast(page, Number(out.goal.tick) + 2000);
  await page.waitForFunction((tt) => Number(document.getElementById("tool").dataset.tick) > tt,
    WAIT, Number(out.goal.tick) + 2000);
  out.panels = await panels(page);
  out.tool = await toolShown(page);
  await page.screenshot({ path: `${shotDir}/hmi-${arm}.png` });
} catch (e) {
  console.error(`hmi_boom: ${JSON.stringify(out).slice(0, 1500)}`);
  console.error(`hmi_boom: ${e.stack || e}`);
  await browser.close().catch(() => {});
  process.exit(1);
}
await browser.close();
process.stdout.write(JSON.stringify(out) + "\n", () => process.exit(0));
