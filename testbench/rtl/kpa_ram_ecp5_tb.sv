// kpa_ram_ecp5_tb: rtl/kpa_ram_ecp5.sv (on the DP16KD model dp16kd_model.sv) beside the generic
// rtl/kpa_ram.sv with OutReg = 1, for six shapes that use every DP16KD width (x18 .. x1), the
// shapes of kpa_detect's users among them. Both get the same writes and reads; each address is
// taken modulo the shape's depth, and a write that would hit the address read in the same
// cycle is dropped for both (neither RAM defines that read). mismatch_o[k] is sticky: shape k's
// outputs differed in a cycle after the first read's data arrived.
module kpa_ram_ecp5_tb (
  input  logic        clk_i,
  input  logic        we_i,
  input  logic [13:0] waddr_i,
  input  logic [47:0] wdata_i,
  input  logic        re_i,
  input  logic [13:0] raddr_i,
  output logic [5:0]  mismatch_o,
  output logic [47:0] rdata0_o     // shape 0's output (the generic RAM's), for the harness
);

  localparam int unsigned NumShapes = 6;
  localparam int unsigned ShapeWidth [NumShapes] = '{48, 16, 30, 16, 3, 2};
  localparam int unsigned ShapeDepth [NumShapes] = '{1920, 1920, 4096, 536, 8192, 12000};

  logic [1:0] re_q;  // a read issued 1 and 2 cycles ago
  logic       started_q;

  always_ff @(posedge clk_i) begin
    re_q <= {re_q[0], re_i};
    if (re_q[1]) started_q <= 1'b1;
  end

  initial started_q = 1'b0;

  for (genvar k = 0; k < NumShapes; k++) begin : g_shape
    localparam int unsigned W = ShapeWidth[k];
    localparam int unsigned D = ShapeDepth[k];
    localparam int unsigned A = $clog2(D);

    logic [A-1:0] waddr, raddr;
    logic         we;
    logic [W-1:0] rdata_ebr, rdata_ref;
    assign waddr = A'(32'(waddr_i) % D);
    assign raddr = A'(32'(raddr_i) % D);
    assign we    = we_i && !(re_i && waddr == raddr);

    kpa_ram_ecp5 #(.Width(W), .Depth(D)) u_ebr (
      .clk_i, .we_i(we), .waddr_i(waddr), .wdata_i(wdata_i[W-1:0]), .re_i, .raddr_i(raddr),
      .rdata_o(rdata_ebr)
    );
    kpa_ram #(.Width(W), .Depth(D), .OutReg(1'b1)) u_ref (
      .clk_i, .we_i(we), .waddr_i(waddr), .wdata_i(wdata_i[W-1:0]), .re_i, .raddr_i(raddr),
      .rdata_o(rdata_ref)
    );

    logic mismatch_q;
    always_ff @(posedge clk_i) begin
      if (started_q && rdata_ebr != rdata_ref) mismatch_q <= 1'b1;
    end
    initial mismatch_q = 1'b0;
    assign mismatch_o[k] = mismatch_q;

    if (k == 0) begin : g_out
      assign rdata0_o = 48'(rdata_ref);
    end
  end

endmodule
