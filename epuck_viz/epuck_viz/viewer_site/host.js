// Renders Foxglove Studio's App with what a desktop or web build would give it: settings and
// layouts kept in memory (nothing survives a reload, nothing is written to the browser's
// storage), one layout (layout.json, served by epuck_viz.viewer, selected by the page's
// ?layoutId=epuck-ann) and the Foxglove WebSocket data source (?ds=foxglove-websocket&ds.url=...).
"use strict";
(async function main() {
  const studio = window;          // the bundle's UMD wrapper puts its exports on window
  const LAYOUT_ID = "epuck-ann";

  const settings = new Map();
  const listeners = new Map();
  const appConfiguration = {
    get: (key) => settings.get(key),
    set: async (key, value) => {
      settings.set(key, value);
      (listeners.get(key) || []).forEach((cb) => cb(value));
    },
    addChangeListener: (key, cb) => listeners.set(key, [...(listeners.get(key) || []), cb]),
    removeChangeListener: (key, cb) => listeners.set(key, (listeners.get(key) || []).filter((c) => c !== cb)),
  };

  const data = await (await fetch("layout.json")).json();
  const layouts = new Map([[LAYOUT_ID, {
    id: LAYOUT_ID, name: "epuck-ann", permission: "CREATOR_WRITE",
    baseline: { data, savedAt: undefined }, working: undefined, syncInfo: undefined,
  }]]);
  const layoutStorage = {
    list: async () => [...layouts.values()],
    get: async (_namespace, id) => layouts.get(id),
    put: async (_namespace, layout) => { layouts.set(layout.id, layout); return layout; },
    delete: async (_namespace, id) => { layouts.delete(id); },
    importLayouts: async () => {},
    migrateUnnamespacedLayouts: async () => {},
  };

  await studio.initI18n();
  ReactDOM.render(React.createElement(studio.App, {
    deepLinks: [window.location.href],
    dataSources: [new studio.FoxgloveWebSocketDataSourceFactory()],
    appConfiguration,
    layoutStorage,
    extensionLoaders: [],
    enableGlobalCss: true,
  }), document.getElementById("root"));
})();
