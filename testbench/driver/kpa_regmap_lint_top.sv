// Lint harness of the generated register-map package (build*/generated/kpa_regmap_pkg.sv):
// a read-only decode of the constant registers, so that verilator --lint-only -Wall checks
// the package's syntax and widths. Not part of the accelerator.
module kpa_regmap_lint_top
  import kpa_regmap_pkg::*;
(
  input  logic [RegAddrBits-1:0] addr_i,
  output logic [31:0]            rdata_o
);
  always_comb begin
    unique case (addr_i)
      IdOffset:        rdata_o = IdReset;
      VersionOffset:   rdata_o = VersionReset;
      MaxFrameOffset:  rdata_o = MaxFrameReset;
      MaxLevelsOffset: rdata_o = MaxLevelsReset;
      CtrlOffset:      rdata_o = CtrlReset;
      default:         rdata_o = '0;
    endcase
  end
endmodule
