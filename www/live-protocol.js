// @ts-check
// Live mode's worker protocol (live-worker.js ↔ live.js): message kinds and constructors.
//
// Page → worker:  live-start  {type, case, speed}   a new live run of the case (replaces any)
//                 live-set    {type, settings}       change the run from its next step:
//                             {tools_on?, amplitude_n?, frequency_hz?, hook_speed_m_s?, wob_n?}
//                 live-speed  {type, speed}          simulated s per wall s (Infinity: as fast as it can)
//                 live-pause  {type, paused}
// Worker → page:  live-ready  {type, info}           the run is set up (LiveInfo of the wasm binding)
//                 live-update {type, info, samples, profile, changes, stats}
//                             samples: the LiveSamples since the last update (Float64Arrays, transferred);
//                             profile: {md_m, mu} friction coefficient along the string;
//                             changes: [{time_s, settings}] applied since the last update, at that
//                             simulated time; stats: {simS, wallS, computeS, updates}
//                 live-error  {type, kind, message, fields}

export const LIVE = Object.freeze({
  START: 'live-start',
  SET: 'live-set',
  SPEED: 'live-speed',
  PAUSE: 'live-pause',
  READY: 'live-ready',
  UPDATE: 'live-update',
  ERROR: 'live-error',
});

/** Updates a second the worker aims at: smooth scrolling, and a change is taken within ~70 ms. */
export const UPDATES_PER_S = 15;

export const liveStart = (caseObj, speed) => ({ type: LIVE.START, case: caseObj, speed });
export const liveSet = (settings) => ({ type: LIVE.SET, settings });
export const liveSpeed = (speed) => ({ type: LIVE.SPEED, speed });
export const livePause = (paused) => ({ type: LIVE.PAUSE, paused });
export const liveReady = (info) => ({ type: LIVE.READY, info });
export const liveUpdate = (info, samples, profile, changes, stats) => ({ type: LIVE.UPDATE, info, samples, profile, changes, stats });
export const liveError = ({ kind, message, fields = [] }) => ({ type: LIVE.ERROR, kind, message, fields });
