#version 460
// ShadowPass fragment stage: nothing to write, the depth attachment is the output.
void main() {}
