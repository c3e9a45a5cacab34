// The README's picture of the live view (docs/foxglove/README.md):
//   node shoot.mjs UPSTREAM_URL OUT.png SECONDS
// serves this page (Foxglove Studio's core with our layout) on loopback, connects it to the running
// `scripts/iauv live` at UPSTREAM_URL through a protocol-name shim, and takes a screenshot in headless
// Chromium (/usr/bin/chromium) SECONDS after the viewer connected (it prints "viewer connected": start
// the mission or the replay then). The robot description the page's URDF
// layer reads is taken from the server first (/iauv/robot_description, a latched std_msgs/String).
import { readFile } from "node:fs/promises";
import { createServer } from "node:http";
import { dirname, extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import WebSocket, { WebSocketServer } from "ws";

const [upstream, out, seconds] = process.argv.slice(2);
const here = dirname(fileURLToPath(import.meta.url));
const files = { "/layout.json": join(here, "..", "iauv-layout.json") };

/** The first message on `topic`, as its CDR bytes (Foxglove WebSocket protocol v1: advertise, subscribe,
 * then binary MessageData: opcode 1, subscription id, log time, payload). */
function firstMessage(topic) {
  return new Promise((resolve, reject) => {
    const client = new WebSocket(upstream, ["foxglove.sdk.v1"]);
    client.on("error", reject);
    client.on("message", (data, binary) => {
      if (!binary) {
        const message = JSON.parse(data.toString());
        const channel = message.op === "advertise" && message.channels.find((c) => c.topic === topic);
        if (channel) client.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: channel.id }] }));
      } else if (data[0] === 1) {
        client.close();
        resolve(data.subarray(1 + 4 + 8));
      }
    });
  });
}
const description = await firstMessage("/iauv/robot_description");
// std_msgs/String in CDR: a 4-byte encapsulation header, the length (with its NUL), the characters
const length = description.readUInt32LE(4);
const urdf = description.subarray(8, 8 + length - 1);
const types = { ".html": "text/html", ".js": "text/javascript", ".json": "application/json", ".wasm": "application/wasm" };

const http = createServer(async (request, response) => {
  const path = new URL(request.url, "http://localhost").pathname;
  const file = files[path] ?? join(here, normalize(path));
  try {
    const body = path === "/robot.urdf" ? urdf : await readFile(file);
    response.writeHead(200, { "content-type": types[extname(file)] ?? "application/octet-stream" });
    response.end(body);
  } catch {
    response.writeHead(404).end();
  }
});
await new Promise((resolve) => http.listen(0, "127.0.0.1", resolve));

// The core (2023) offers the protocol as "foxglove.websocket.v1"; foxglove-sdk servers name the same
// messages "foxglove.sdk.v1", as today's Foxglove offers them.
const shim = new WebSocketServer({
  port: 0,
  host: "127.0.0.1",
  handleProtocols: (offered) => (offered.has("foxglove.websocket.v1") ? "foxglove.websocket.v1" : false),
});
await new Promise((resolve) => shim.on("listening", resolve));
const connected = new Promise((resolve) => shim.once("connection", resolve));
shim.on("connection", (viewer) => {
  const pending = [];
  const server = new WebSocket(upstream, ["foxglove.sdk.v1"]);
  server.on("open", () => pending.splice(0).forEach(([data, binary]) => server.send(data, { binary })));
  server.on("message", (data, binary) => viewer.send(data, { binary }));
  viewer.on("message", (data, binary) =>
    server.readyState === WebSocket.OPEN ? server.send(data, { binary }) : pending.push([data, binary]),
  );
  server.on("close", () => viewer.close());
  server.on("error", () => viewer.close());
  viewer.on("close", () => server.close());
});

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
page.on("pageerror", (error) => console.error("page error:", String(error).slice(0, 300)));
const source = `ds=foxglove-websocket&ds.url=ws://127.0.0.1:${shim.address().port}&layoutId=iauv`;
await page.goto(`http://127.0.0.1:${http.address().port}/index.html?${source}`);
await connected;
console.log("viewer connected");
await page.waitForTimeout(Number(seconds) * 1000);
await page.screenshot({ path: out });
await browser.close();
shim.close();
http.close();
