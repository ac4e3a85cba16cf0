#!/usr/bin/env node
// The independent side of slung's MAVLink codec test (tests/mavlink/node_crosscheck_test.cpp),
// on node-mavlink and mavlink-mappings (versions pinned in package-lock.json).
//
//   node crosscheck.cjs decode < frames.hex   one frame per line (hex) -> one JSON line each:
//       {"crc_ok":bool,"msgid":N,"len":N,"seq":N,"sysid":N,"compid":N,"fields":{xml_name:value}}
//   node crosscheck.cjs encode < specs.jsonl  {"msgid","seq","sysid","compid","fields"} per line
//       -> one hex frame per line, serialised by node-mavlink's MavLinkProtocolV2
//
// Field names are common.xml's (snake_case); 64-bit integers travel as decimal strings, arrays
// as JSON arrays, char[] as strings.
'use strict'
const readline = require('node:readline')
const { minimal, common, MavLinkProtocolV2, x25crc } = require('node-mavlink')

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY }

function toJson(value) {
  if (typeof value === 'bigint') return value.toString()
  if (Array.isArray(value)) return value.map(toJson)
  return value
}

function fromJson(type, value) {
  if (type === 'int64_t' || type === 'uint64_t') return BigInt(value)
  if (type === 'int64_t[]' || type === 'uint64_t[]') return value.map(v => BigInt(v))
  return value
}

function decode(line) {
  const buffer = Buffer.from(line.trim(), 'hex')
  const protocol = new MavLinkProtocolV2()
  const header = protocol.header(buffer)
  const clazz = REGISTRY[header.msgid]
  if (!clazz) throw new Error(`unknown msgid ${header.msgid}`)
  const crc = x25crc(buffer, 1, 2, clazz.MAGIC_NUMBER)
  const data = protocol.data(protocol.payload(buffer), clazz)
  const fields = {}
  for (const f of clazz.FIELDS) fields[f.source] = toJson(data[f.name])
  return {
    crc_ok: crc === protocol.crc(buffer),
    msgid: header.msgid,
    len: header.payloadLength,
    seq: header.seq,
    sysid: header.sysid,
    compid: header.compid,
    fields,
  }
}

function encode(line) {
  const spec = JSON.parse(line)
  const clazz = REGISTRY[spec.msgid]
  if (!clazz) throw new Error(`unknown msgid ${spec.msgid}`)
  const message = new clazz()
  for (const f of clazz.FIELDS) {
    if (!(f.source in spec.fields)) throw new Error(`${clazz.MSG_NAME}: field ${f.source} missing`)
    message[f.name] = fromJson(f.type, spec.fields[f.source])
  }
  const protocol = new MavLinkProtocolV2(spec.sysid, spec.compid)
  return protocol.serialize(message, spec.seq).toString('hex')
}

const mode = process.argv[2]
if (mode !== 'decode' && mode !== 'encode') {
  console.error('usage: crosscheck.cjs decode|encode < input')
  process.exit(2)
}
const rl = readline.createInterface({ input: process.stdin })
const out = []
rl.on('line', line => {
  if (line.trim() === '') return
  out.push(mode === 'decode' ? JSON.stringify(decode(line)) : encode(line))
})
rl.on('close', () => process.stdout.write(out.join('\n') + '\n'))
