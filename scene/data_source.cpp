#include "scene/data_source.h"

#include <stdexcept>

#include "scene/quake_source.h"

namespace gt::scene {

std::unique_ptr<DataSource> makeDataSource(const DataSettings& settings) {
  switch (settings.source) {
    case DataSourceKind::Quake:
      return std::make_unique<QuakeSource>(settings.quake);
  }
  throw std::logic_error("unknown data source kind");
}

}  // namespace gt::scene
