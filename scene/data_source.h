// The data-source factory: one place that maps [data] source = "..." to a reader.
#pragma once

#include <memory>

#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

std::unique_ptr<DataSource> makeDataSource(const DataSettings& settings);

}  // namespace gt::scene
