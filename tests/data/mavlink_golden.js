// Golden ADSB_VEHICLE (id 246) frames for tests/traffic_mavlink_test.cc, made by an independent
// MAVLink implementation: the npm package node-mavlink 2.3.0, whose message definitions come
// from mavlink-mappings 1.0.21-20250824-1 (generated from MAVLink's common.xml); run with node
// 20. From the repository root, with the package installed in a scratch folder it ignores:
//   mkdir -p build-golden && (cd build-golden && npm install node-mavlink@2.3.0)
//   NODE_PATH=build-golden/node_modules node tests/data/mavlink_golden.js
// It prints the frames as the C++ byte lists pasted into the test.
'use strict';
const { MavLinkProtocolV1, MavLinkProtocolV2, common } = require('node-mavlink');

function Message(tslc, emitterType) {
  const m = new common.AdsbVehicle();
  m.ICAOAddress = 0x3C6DD4;
  m.lat = -338688123;        // degE7: 33.8688123 S
  m.lon = 1512093456;        // degE7: 151.2093456 E
  m.altitude = 456789;       // mm: 456.789 m
  m.heading = 31415;         // cdeg: 314.15 deg
  m.horVelocity = 4321;      // cm/s
  m.verVelocity = -432;      // cm/s, positive up
  m.callsign = 'RESCUE42';   // all eight characters; the ninth byte is the NUL
  m.emitterType = emitterType;
  m.tslc = tslc;             // s
  const F = common.AdsbFlags;
  m.flags = F.VALID_COORDS | F.VALID_ALTITUDE | F.VALID_HEADING | F.VALID_VELOCITY | F.VALID_CALLSIGN |
            F.VALID_SQUAWK | F.VERTICAL_VELOCITY_VALID | F.BARO_VALID;  // 447
  m.squawk = 7700;           // the code in decimal, as common.xml says
  m.altitudeType = common.AdsbAltitudeType.GEOMETRIC;  // 1
  return m;
}

const hex = (b) => Array.from(b, (x) => '0x' + x.toString(16).padStart(2, '0').toUpperCase()).join(', ');
const kSeq = 201, kSys = 17, kComp = 156;  // 156: MAV_COMP_ID_ADSB
const full = Message(3, common.AdsbEmitterType.ROTOCRAFT);
console.log('v2:', hex(new MavLinkProtocolV2(kSys, kComp).serialize(full, kSeq)));
console.log('v1:', hex(new MavLinkProtocolV1(kSys, kComp).serialize(full, kSeq)));
// tslc and emitter_type zero: MAVLink 2 truncates the payload's trailing zero bytes.
console.log('v2 truncated:', hex(new MavLinkProtocolV2(kSys, kComp).serialize(Message(0, common.AdsbEmitterType.NO_INFO), kSeq)));
