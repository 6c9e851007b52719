// The translation unit a precompiled header is built with
// (cmake/TracerPch.cmake); it defines nothing of its own.
