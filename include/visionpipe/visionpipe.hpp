// visionpipe SDK: everything a plugin needs, in one include.
#pragma once

#include "visionpipe/codec.hpp"
#include "visionpipe/error.hpp"
#include "visionpipe/frames.hpp"
#include "visionpipe/io.hpp"
#include "visionpipe/packet.hpp"
#include "visionpipe/params.hpp"
#include "visionpipe/plugin.hpp"
#include "visionpipe/stage.hpp"
#include "visionpipe/types.hpp"
#include "visionpipe/version.hpp"
