// An independent client of the Foxglove WebSocket protocol (tests/e2e/test_live.py): connects to URL,
// subscribes to TOPICS, decodes each message with its advertised ros2msg schema and prints one JSON
// line per message; exits after SECONDS. Usage: node client.mjs URL SECONDS TOPIC...
import { createHash } from "node:crypto";
import rosmsg from "@foxglove/rosmsg";
import serialization from "@foxglove/rosmsg2-serialization";
import protocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { parse } = rosmsg;
const { MessageReader } = serialization;
const { FoxgloveClient } = protocol;

const [url, seconds, ...topics] = process.argv.slice(2);
const subscriptions = new Map();

function stamp(header) {
  return Number(header.stamp.sec) * 1e9 + Number(header.stamp.nanosec);
}

function summary(topic, message) {
  if (topic.endsWith("joint_states")) {
    return { stamp: stamp(message.header), name: message.name, position: Array.from(message.position) };
  }
  if (topic === "/tf") {
    return {
      transforms: message.transforms.map((t) => ({
        stamp: stamp(t.header),
        parent: t.header.frame_id,
        child: t.child_frame_id,
        translation: [t.transform.translation.x, t.transform.translation.y, t.transform.translation.z],
        rotation: [t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w],
      })),
    };
  }
  if (topic.endsWith("image_raw")) {
    return {
      stamp: stamp(message.header),
      width: message.width,
      height: message.height,
      image_encoding: message.encoding,
      sha256: createHash("sha256").update(message.data).digest("hex"),
    };
  }
  return {};
}

function connect() {
  // foxglove-sdk's server speaks the protocol as "foxglove.sdk.v1", the same messages as ws-protocol's v1
  const subprotocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL, "foxglove.sdk.v1"];
  const client = new FoxgloveClient({ ws: new WebSocket(url, subprotocols) });
  client.on("error", () => {});
  client.on("close", () => setTimeout(connect, 200)); // not up yet: try again
  const advertised = new Map(); // channel id -> [channel, subscription id]
  const heard = new Set(); // channel ids a message came on
  const subscribe = (channel) => {
    const reader = new MessageReader(parse(channel.schema, { ros2: true }));
    const id = client.subscribe(channel.id);
    subscriptions.set(id, { channel, reader });
    advertised.set(channel.id, [channel, id]);
  };
  client.on("advertise", (channels) => channels.filter((c) => topics.includes(c.topic)).forEach(subscribe));
  // foxglove-sdk 0.30.3 once answered a subscription that followed its channel's advertisement at once with
  // "unknown channel" (a loaded machine): a channel that stays silent for 3 s is subscribed to again.
  const retry = setInterval(() => {
    for (const [channel, id] of advertised.values()) {
      if (heard.has(channel.id)) continue;
      client.unsubscribe(id);
      subscriptions.delete(id);
      subscribe(channel);
    }
  }, 3000);
  client.on("close", () => clearInterval(retry));
  client.on("message", ({ subscriptionId, data }) => {
    const subscription = subscriptions.get(subscriptionId);
    if (subscription === undefined) return; // a subscription given up on, still delivering
    const { channel, reader } = subscription;
    heard.add(channel.id);
    const message = reader.readMessage(data);
    const line = { topic: channel.topic, schema: channel.schemaName, encoding: channel.encoding };
    console.log(JSON.stringify({ ...line, ...summary(channel.topic, message) }));
  });
}

connect();
setTimeout(() => process.exit(0), Number(seconds) * 1000);
