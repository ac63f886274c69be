// The table-interpolating LocalModel (runtime/local_model.h). Work in progress: until the HDF5 reader
// lands this refuses with a clear message, so code written against the interface links and fails loudly.
#include "common/errors.h"
#include "runtime/local_model.h"

namespace vasotone {

std::unique_ptr<LocalModel> make_table_local_model(const Parameters&, const LocalModelOptions& o) {
  throw InputError("table local model not implemented yet (table '" +
                   (o.table_path.empty() ? default_table_path() : o.table_path) + "')");
}

}  // namespace vasotone
