// Every standard message type of the core.
#pragma once

#include "percept/messages/actuator_commands.hpp"
#include "percept/messages/angle_histogram.hpp"
#include "percept/messages/audio_frame.hpp"
#include "percept/messages/detections.hpp"
#include "percept/messages/direction_estimate.hpp"
#include "percept/messages/event.hpp"
#include "percept/messages/flag.hpp"
#include "percept/messages/fused_estimate.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/pose.hpp"
#include "percept/messages/time_differences.hpp"
#include "percept/messages/tracks.hpp"
#include "percept/messages/truth.hpp"
