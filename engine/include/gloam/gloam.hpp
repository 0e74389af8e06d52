#pragma once
// Everything a host application needs.
#include "context.hpp"
#include "error.hpp"
#include "exr.hpp"
#include "frame.hpp"
#include "frame_plan.hpp"
#include "load_options.hpp"
#include "minification.hpp"
#include "output.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "settings.hpp"
