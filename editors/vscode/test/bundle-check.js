// Loads the bundled client (out/extension.js) with a stub `vscode` module and checks that it
// needs nothing else at run time (vscode-languageclient is bundled) and exports activate/deactivate.
'use strict';
const Module = require('node:module');
const path = require('node:path');
const assert = require('node:assert/strict');

const stub = () =>
  new Proxy(function () {}, {
    get: (_t, prop) => (prop === Symbol.toPrimitive ? () => '' : prop === 'then' ? undefined : stub()),
    apply: () => stub(),
    construct: () => stub(),
  });
const load = Module._load;
Module._load = function (request, parent, isMain) {
  if (request === 'vscode') return stub();
  if (!request.startsWith('node:') && !Module.builtinModules.includes(request) && !request.startsWith('.') && !path.isAbsolute(request)) {
    throw new Error(`the bundle requires '${request}' at run time: it must be bundled`);
  }
  return load.call(this, request, parent, isMain);
};
const ext = require(path.join(__dirname, '..', 'out', 'extension.js'));
assert.equal(typeof ext.activate, 'function');
assert.equal(typeof ext.deactivate, 'function');
console.log('bundle ok: out/extension.js exports activate and deactivate');
