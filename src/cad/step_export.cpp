#include "cad/step_export.hpp"

#include <APIHeaderSection_MakeHeader.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <Standard_Version.hxx>
#include <StepBasic_Product.hxx>
#include <StepData_StepModel.hxx>
#include <TCollection_HAsciiString.hxx>
#include <mutex>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"

namespace fingerforge::detail {

namespace {

// The STEP header's FILE_NAME.time_stamp; OCCT would stamp the current time.
constexpr const char* kFixedTimeStamp = "2024-01-01T00:00:00";

std::mutex& writer_mutex() {
  static std::mutex m;
  return m;
}

Handle(TCollection_HAsciiString) h(const std::string& s) { return new TCollection_HAsciiString(s.c_str()); }

}  // namespace

void write_step_reproducible(const TopoDS_Shape& shape, const std::filesystem::path& path, const StepHeader& header) {
  const std::string target = path.string();
  // XSTEP parameters are process-wide statics: one writer at a time.
  std::lock_guard lock(writer_mutex());
  try {
    // OCCT prints transfer statistics to stdout through its default messenger.
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    STEPControl_Controller::Init();  // defines the statics set below
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    Interface_Static::SetCVal("write.step.unit", "MM");
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    Interface_Static::SetCVal("write.step.product.name", header.product_name.c_str());

    STEPControl_Writer writer;
    if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone) {
      throw InputError(target + ": OpenCASCADE could not translate the shape to STEP");
    }
    // OCCT names the product "<write.step.product.name> <n>" with a process-wide counter
    // n; name it ourselves so that the bytes do not depend on what was written before.
    const Handle(StepData_StepModel) model = writer.Model();
    for (Standard_Integer i = 1; i <= model->NbEntities(); ++i) {
      const Handle(StepBasic_Product) product = Handle(StepBasic_Product)::DownCast(model->Value(i));
      if (product.IsNull()) continue;
      product->SetId(h(header.product_name));
      product->SetName(h(header.product_name));
    }
    APIHeaderSection_MakeHeader make(model);
    make.SetName(h(path.filename().string()));
    make.SetTimeStamp(h(kFixedTimeStamp));
    make.SetAuthorValue(1, h("fingerforge"));
    make.SetOrganizationValue(1, h("fingerforge project"));
    make.SetPreprocessorVersion(h(std::string("Open CASCADE ") + OCC_VERSION_COMPLETE));
    make.SetOriginatingSystem(h(std::string("fingerforge ") + kVersion));
    make.SetAuthorisation(h("none"));
    make.SetDescriptionValue(1, h(header.description));

    if (writer.Write(target.c_str()) != IFSelect_RetDone) {
      throw InputError(target + ": cannot write the STEP file (is the folder writable?)");
    }
  } catch (const Standard_Failure& e) {
    throw InputError(target + ": OpenCASCADE failed while writing STEP (" + e.DynamicType()->Name() + ": " +
                     e.GetMessageString() + ")");
  }
}

}  // namespace fingerforge::detail
