import type * as THREE from 'three';
import { raySteps, type DemoState } from '../state';
import { AOTargetPass } from './FullscreenPass';
import type { GeometryPass } from './GeometryPass';
import type { Noise } from './Noise';

/**
 * Base of the two AO estimators (SSAO, the SAAO axes): the uniforms of
 * common/occlusion.glsl and common/adaptive.glsl, set from the state. `moments` (where
 * fp32 filters): K goes out as moments keyed by its surface (aoOutput, AO_MOMENTS), for
 * the blurs over moments (BlurPass `moments`); else with its surface (aoPack).
 */
export class OcclusionPass extends AOTargetPass {
  constructor(stage: string, fragment: string, private readonly method: 'ssao' | 'saao', gbuffer: GeometryPass, noise: Noise,
    moments: boolean, uniforms: Record<string, THREE.IUniform>, defines: Record<string, string | number> = {}) {
    super(stage, fragment, {
      ...gbuffer.uniforms,
      ...noise.uniforms,
      // its own: the G-buffer's depth, or at half resolution its downsampled copy (Pipeline)
      tDepth: { value: gbuffer.uniforms.tDepth.value },
      radius: { value: 0.5 },
      bias: { value: 0.01 },
      steps: { value: 4 },
      adaptive: { value: true },
      viewHeight: { value: 1 },
      ...uniforms,
    }, { RANGE_TEST: 0, AO_MOMENTS: Number(moments), ...defines });
    // marked so for kReader; the Pipeline filters it with the other AO targets
    this.target.texture.userData.moments = moments;
  }

  setSize(w: number, h: number): void {
    super.setSize(w, h);
    this.material.uniforms.viewHeight.value = h;
  }

  /** The depth texture the taps read: the G-buffer's, or its copy at the AO size. */
  setDepth(t: THREE.Texture): void {
    this.material.uniforms.tDepth.value = t;
  }

  update(s: DemoState): void {
    const u = this.material.uniforms;
    u.radius.value = s.radius;
    u.bias.value = s.bias;
    u.steps.value = raySteps(s, this.method);
    this.setDefines({ RANGE_TEST: Number(s.occlusion === 'range') });
    u.adaptive.value = s.adaptive;
  }
}
