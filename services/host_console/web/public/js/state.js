// The page's state, shared by every part of the web console (the plots' buffers are in
// plots.js).

export const state = {
  alarms: new Map(),      // alarm_id -> AlarmEntry
  pendingAcks: new Set(), // alarm ids with a POST in flight
  status: null,           // the latest StatusPoint
  monitorLive: true,
  statusCount: 0,         // status events received (not counting snapshot trends)
  lastSnapshotAt: null,   // performance.now() of the latest snapshot
  vehicleFilter: null,    // vehicle id from a tile click, or null
  session: null,          // GET /api/session: {login, user}; with a login, acks are the user's
  windowS: 120,
  platoon: null,          // the platoon asked for (?platoon=P, a fleet row's click), or null: the default
  shownPlatoon: null,     // the platoon the server feeds this page (the snapshot's platoon)
  fleet: null,            // the latest Fleet (every platoon heard: /api/fleet, `fleet` events)
  events: null,           // the EventSource
  viewMode: 'auto',       // plots: one per residual and vehicle; compact: grouped and heat map
  drillStartedAt: null,   // performance.now() of the latest platoon switch (for tests)
};
