import { test, expect } from '@playwright/test';
import { roundOrder } from '../../bench/timing';

test('the bench rotates each page\'s configs within their block: every config once per round, a different one first after the peers', () => {
  const configs = ['def', 'a', 'b', 'off', 'p1', 'p2'].map((id) => ({ id, peer: id.startsWith('p') }));
  const block = (c: { peer: boolean }) => (c.peer ? 'peer' : 'demo');
  const rounds = [0, 1, 2].map((r) => roundOrder(configs, r, block).map((c) => c.id));
  for (const order of rounds) {
    expect([...order].sort()).toEqual(configs.map((c) => c.id).sort());
    // the demo's block, then the peers': two page switches per round
    expect(order.slice(4).every((id) => id.startsWith('p'))).toBe(true);
  }
  // each round ends on the peers' tab, so the next round's first config follows it
  expect(rounds.map((o) => o[0])).toEqual(['def', 'a', 'b']);
});
