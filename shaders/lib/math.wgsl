// Constants every shader means the same by.

const PI: f32 = 3.14159265358979;
