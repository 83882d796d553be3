// Golden frames of the autopilot-side messages (HEARTBEAT, ATTITUDE, LOCAL_POSITION_NED,
// GLOBAL_POSITION_INT, SET_POSITION_TARGET_LOCAL_NED, COLLISION) for
// tests/traffic_mavlink_autopilot_test.cc, made by the independent implementation that made
// mavlink_golden.js's: the npm package node-mavlink 2.3.0 (message definitions from
// mavlink-mappings 1.0.21-20250824-1, generated from common.xml and minimal.xml), under node 20.
// From the repository root, with the package installed in a scratch folder git ignores:
//   mkdir -p build-golden && (cd build-golden && npm install node-mavlink@2.3.0)
//   NODE_PATH=build-golden/node_modules node tests/data/mavlink_autopilot_golden.js
// Every float is exact in single precision, so both sides round nothing.
'use strict';
const { MavLinkProtocolV2, common, minimal } = require('node-mavlink');

const hex = (b) => Array.from(b, (x) => '0x' + x.toString(16).padStart(2, '0').toUpperCase()).join(', ');
const v2 = (sys, comp, m, seq) => hex(new MavLinkProtocolV2(sys, comp).serialize(m, seq));

const hb = new minimal.Heartbeat();
hb.type = 18;              // MAV_TYPE_ONBOARD_CONTROLLER
hb.autopilot = 8;          // MAV_AUTOPILOT_INVALID
hb.baseMode = 0;
hb.customMode = 0x01020304;
hb.systemStatus = 4;       // MAV_STATE_ACTIVE
hb.mavlinkVersion = 3;
console.log('heartbeat:', v2(1, 191, hb, 7));

const att = new common.Attitude();
att.timeBootMs = 123456;
att.roll = 0.125; att.pitch = -0.0625; att.yaw = 2.5;
att.rollspeed = 0.5; att.pitchspeed = -0.25; att.yawspeed = 0.03125;
console.log('attitude:', v2(1, 1, att, 8));

const lp = new common.LocalPositionNed();
lp.timeBootMs = 123500;
lp.x = 512.25; lp.y = -96.5; lp.z = -100.0; lp.vx = 20.0; lp.vy = 20.0; lp.vz = -0.125;
console.log('local position:', v2(1, 1, lp, 9));

const gp = new common.GlobalPositionInt();
gp.timeBootMs = 123600;
gp.lat = 483537000; gp.lon = 117861000; gp.alt = 550000; gp.relativeAlt = 100000;
gp.vx = 2000; gp.vy = -2000; gp.vz = 12; gp.hdg = 31500;
console.log('global position:', v2(1, 1, gp, 10));

const sp = new common.SetPositionTargetLocalNed();
sp.timeBootMs = 123700;
sp.targetSystem = 1; sp.targetComponent = 1; sp.coordinateFrame = 1;  // MAV_FRAME_LOCAL_NED
sp.typeMask = 3135;  // acceleration only: position, velocity, yaw and yaw rate ignored
sp.afx = -7.5; sp.afy = 3.25; sp.afz = 0.0;
console.log('setpoint:', v2(1, 191, sp, 11));

const co = new common.Collision();
co.src = 0;  // MAV_COLLISION_SRC_ADSB
co.id = 0x3C6DD4;
co.action = 3;  // MAV_COLLISION_ACTION_MOVE_HORIZONTALLY
co.threatLevel = 2;  // MAV_COLLISION_THREAT_LEVEL_HIGH
co.timeToMinimumDelta = 8.5; co.altitudeMinimumDelta = 30.0; co.horizontalMinimumDelta = 12.75;
console.log('collision:', v2(1, 191, co, 12));
