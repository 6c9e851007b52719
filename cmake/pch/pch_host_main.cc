// The executable a precompiled header for executables is built with
// (cmake/TracerPch.cmake); never run.
int main() { return 0; }
