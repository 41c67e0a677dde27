import * as THREE from 'three';
import { rotationNoise } from '../kernel';

/** The 4x4 rotation-noise texture, tiled so one texel covers one AO pixel. */
export class Noise {
  private readonly texture: THREE.DataTexture;
  private seed = -1;
  readonly uniforms: { tNoise: THREE.IUniform<THREE.Texture>; noiseScale: THREE.IUniform<THREE.Vector2> };

  constructor() {
    this.texture = new THREE.DataTexture(new Float32Array(64), 4, 4, THREE.RGBAFormat, THREE.FloatType);
    this.texture.wrapS = this.texture.wrapT = THREE.RepeatWrapping;
    this.texture.minFilter = this.texture.magFilter = THREE.NearestFilter;
    this.texture.generateMipmaps = false;
    this.uniforms = { tNoise: { value: this.texture }, noiseScale: { value: new THREE.Vector2(1, 1) } };
  }

  /** Noise scale from the AO target's real size, never a hard-coded resolution. */
  setSize(w: number, h: number): void {
    this.uniforms.noiseScale.value.set(w / 4, h / 4);
  }

  setSeed(seed: number): void {
    if (seed === this.seed) return;
    this.seed = seed;
    (this.texture.image.data as Float32Array).set(rotationNoise(seed));
    this.texture.needsUpdate = true;
  }

  dispose(): void {
    this.texture.dispose();
  }
}
