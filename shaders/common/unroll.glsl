// Straight-line repetition: UNROLLn(M, B) is M(B) M(B + 1) ... M(B + n - 1), each index a
// constant. src/include.ts unrollCalls() writes a count as such blocks. On SwiftShader a
// loop's body costs far more than the same code unrolled (SSAO's 4 x 8 taps: 79 against
// 62 ms at 640x360 on bunny), as its values go through memory every iteration.
#define UNROLL1(M, B) M(B)
#define UNROLL2(M, B) UNROLL1(M, B) UNROLL1(M, (B) + 1)
#define UNROLL4(M, B) UNROLL2(M, B) UNROLL2(M, (B) + 2)
#define UNROLL8(M, B) UNROLL4(M, B) UNROLL4(M, (B) + 4)
#define UNROLL16(M, B) UNROLL8(M, B) UNROLL8(M, (B) + 8)
#define UNROLL32(M, B) UNROLL16(M, B) UNROLL16(M, (B) + 16)
#define UNROLL64(M, B) UNROLL32(M, B) UNROLL32(M, (B) + 32)
