// Foxglove Studio's open-source core (@foxglove/studio-base 1.48, MPL-2.0) with docs/foxglove/iauv-layout.json
// as its one layout, adapted to what this 2023 core knows: its image panel is "ImageViewPanel" (today's
// Foxglove: "Image"), and its URDF layer reads a URL, not a topic (the robot description is served beside
// this page as robot.urdf).
(async () => {
  const layout = await (await fetch("layout.json")).json();
  const renamed = (id) => id.replace(/^Image!/, "ImageViewPanel!");
  layout.configById = Object.fromEntries(Object.entries(layout.configById).map(([id, c]) => [renamed(id), c]));
  layout.layout = JSON.parse(JSON.stringify(layout.layout).replace(/"Image!/g, '"ImageViewPanel!'));
  for (const config of Object.values(layout.configById)) {
    for (const layer of Object.values(config.layers ?? {})) {
      if (layer.layerId === "foxglove.Urdf" && layer.sourceType === "topic") {
        Object.assign(layer, { sourceType: "url", url: new URL("robot.urdf", window.location.href).href });
      }
    }
  }
  const values = new Map();
  const appConfiguration = {
    get: (key) => values.get(key),
    set: async (key, value) => {
      values.set(key, value);
    },
    addChangeListener: () => {},
    removeChangeListener: () => {},
  };
  const stored = new Map([
    ["iauv", { id: "iauv", name: "iauv", permission: "CREATOR_WRITE", baseline: { data: layout, savedAt: undefined } }],
  ]);
  const layoutStorage = {
    list: async () => [...stored.values()],
    get: async (_namespace, id) => stored.get(id),
    put: async (_namespace, entry) => {
      stored.set(entry.id, entry);
      return entry;
    },
    delete: async (_namespace, id) => {
      stored.delete(id);
    },
    importLayouts: async () => {},
  };
  await window.initI18n();
  window.ReactDOM.render(
    window.React.createElement(window.App, {
      deepLinks: [window.location.href],
      appConfiguration,
      dataSources: [new window.FoxgloveWebSocketDataSourceFactory()],
      layoutStorage,
      extensionLoaders: [],
      enableGlobalCss: true,
      enableLaunchPreferenceScreen: false,
    }),
    document.getElementById("root"),
  );
})();
