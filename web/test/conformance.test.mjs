// The whole conformance suite (conformance/) through the WebAssembly decoder under node: every
// stream decodes to its expected frame and stream MD5s, hashed here from the arrays the
// JavaScript module hands out (the lattice and the faces, as the canonical output of clause 8.6
// orders them), and every reject stream fails with its expected error class.
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import test from 'node:test';
import { loadDist, sourceRoot } from '../tools/dist.mjs';

const suite = path.join(sourceRoot, 'conformance');
const { createD3dmc, canonicalRecord, D3dmcError } = await loadDist();
const d3dmc = await createD3dmc();

// decode_args, as d3dmc-dec takes them, to the module's options.
function decodeOptions(folder) {
  const file = path.join(folder, 'decode_args');
  const words = fs.existsSync(file) ? fs.readFileSync(file, 'utf8').trim().split(/\s+/).filter(Boolean) : [];
  const options = { computeMd5: true };
  for (let i = 0; i < words.length; i++) {
    if (words[i] === '--verify') options.verify = true;
    else if (words[i] === '--start') options.start = Number(words[++i]);
    else if (words[i] === '--level') options.level = Number(words[++i]);
    else throw new Error(`${file}: an argument this test does not know: ${words[i]}`);
  }
  return options;
}

const md5 = (bytes) => createHash('md5').update(bytes).digest('hex');
const folders = (kind) => fs.readdirSync(path.join(suite, kind)).filter((name) =>
  fs.existsSync(path.join(suite, kind, name, 'stream.d3dmc'))).sort();

test('the suite is there', () => {
  assert.ok(folders('streams').length >= 30, 'conformance/streams has the streams');
  assert.ok(folders('reject').length >= 40, 'conformance/reject has the reject streams');
});

for (const name of folders('streams')) {
  test(`streams/${name} decodes to its expected MD5s`, () => {
    const folder = path.join(suite, 'streams', name);
    const expected = fs.readFileSync(path.join(folder, 'expected.md5'), 'utf8').trim().split('\n');
    const stream = d3dmc.open(fs.readFileSync(path.join(folder, 'stream.d3dmc')), decodeOptions(folder));
    const whole = createHash('md5');
    const got = [];
    for (let frame; (frame = stream.next()); ) {
      const record = canonicalRecord(frame);
      whole.update(record);
      const hash = md5(record);
      assert.equal(frame.md5, hash, `${name} frame ${frame.index}: the decoder's MD5 and the MD5 of its arrays differ`);
      got.push(`frame ${frame.index} ${hash}`);
      // Positions are lattice_origin + lattice_step * lattice, in float.
      const { latticeOrigin, latticeStep } = stream.info;
      for (let i = 0; i < Math.min(frame.vertexCount * 3, 30); i++)
        assert.equal(frame.positions[i], Math.fround(latticeOrigin[i % 3] + latticeStep * frame.lattice[i]));
    }
    stream.close();
    got.push(`stream ${whole.digest('hex')}`);
    assert.deepEqual(got, expected);
  });
}

for (const name of folders('reject')) {
  test(`reject/${name} is rejected with its error class`, () => {
    const folder = path.join(suite, 'reject', name);
    const expected = fs.readFileSync(path.join(folder, 'expected_error'), 'utf8').trim();
    const bytes = fs.readFileSync(path.join(folder, 'stream.d3dmc'));
    assert.throws(() => {
      const stream = d3dmc.open(bytes, decodeOptions(folder));
      while (stream.next()) {
        // decode to the end or to the error
      }
    }, (error) => {
      assert.ok(error instanceof D3dmcError, `${name}: ${error}`);
      assert.equal(error.kind, expected, `${name}: ${error.message}`);
      assert.ok(error.message.length > 0);
      return true;
    });
  });
}

test('a stream that is not one, and a bad level, are clear errors', () => {
  assert.throws(() => d3dmc.open(new Uint8Array([1, 2, 3, 4, 5, 6])), { kind: 'bad_magic' });
  assert.throws(() => d3dmc.open(new Uint8Array(0)), { kind: 'bad_magic' });
  const bytes = fs.readFileSync(path.join(suite, 'streams', 'BASIC_A_1', 'stream.d3dmc'));
  assert.throws(() => d3dmc.open(bytes, { level: 7 }), { kind: 'settings', message: /level 7/ });
  // Cut inside a unit: truncated, after the frames before the cut.
  const stream = d3dmc.open(bytes.subarray(0, 4000));
  let frames = 0;
  assert.throws(() => { while (stream.next()) frames++; }, { kind: 'truncated' });
  assert.ok(frames >= 1, 'the frames before the cut are delivered');
  assert.throws(() => stream.next(), { kind: 'truncated' }, 'after an error every call repeats it');
});
